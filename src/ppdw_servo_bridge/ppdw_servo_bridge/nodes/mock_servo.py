"""``mock_servo``: a mock servo controller on a pty, to try the bridge without hardware.

Prints the pty path (or the --link path) on the first line of stdout, then serves until SIGINT or
SIGTERM. Run ``mock_servo --help`` for the options.
"""

from __future__ import annotations

import argparse
import logging
import signal
import sys
import threading

from ppdw_servo_bridge.bridge.drivers import PROTOCOLS
from ppdw_servo_bridge.mock.device import EventLog, PtyDevice, ServoEmulator
from ppdw_servo_bridge.mock.maestro import MaestroEmulator
from ppdw_servo_bridge.mock.ssc32 import Ssc32Emulator


def build_parser() -> argparse.ArgumentParser:
    """The command-line interface."""
    p = argparse.ArgumentParser(prog="mock_servo", description=__doc__.splitlines()[0])
    p.add_argument("--protocol", choices=PROTOCOLS, default="maestro", help="controller to emulate")
    p.add_argument("--device-number", type=int, default=12, help="Maestro Pololu-protocol device number")
    p.add_argument("--crc", action="store_true", help="Maestro: require a CRC-7 byte after each command")
    p.add_argument("--channels", type=int, default=24, help="Maestro channel count (6, 12, 18, 24)")
    p.add_argument("--min-us", type=float, default=992.0, help="Maestro per-channel minimum (us)")
    p.add_argument("--max-us", type=float, default=2000.0, help="Maestro per-channel maximum (us)")
    p.add_argument("--home-us", type=float, default=0.0, help="Maestro home pulse on error (0 = off)")
    p.add_argument("--serial-timeout-s", type=float, default=0.0, help="Maestro serial timeout (0 = off)")
    p.add_argument("--link", help="also expose the pty at this path (a symlink, replaced atomically)")
    p.add_argument("--log-csv", help="append every target and error to this CSV file")
    p.add_argument("--quiet", action="store_true", help="log only warnings")
    return p


def make_emulator(args: argparse.Namespace, log: EventLog) -> ServoEmulator:
    """The emulator the arguments ask for."""
    if args.protocol == "ssc32":
        return Ssc32Emulator(log=log)
    return MaestroEmulator(
        device_number=args.device_number,
        crc=args.crc,
        channels=args.channels,
        min_us=args.min_us,
        max_us=args.max_us,
        home_us=args.home_us,
        serial_timeout_s=args.serial_timeout_s,
        log=log,
    )


def main(argv: list[str] | None = None) -> int:
    """Entry point: serve until SIGINT/SIGTERM; exit code 0, or 2 for bad arguments."""
    args = build_parser().parse_args(argv)
    logging.basicConfig(
        level=logging.WARNING if args.quiet else logging.INFO,
        format="[mock_servo] %(levelname)s: %(message)s",
    )
    stop = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    try:
        log = EventLog(args.log_csv, keep=False)
        device = PtyDevice(make_emulator(args, log), link=args.link).start()
    except (OSError, ValueError) as exc:
        print(f"mock_servo: cannot start: {exc}", file=sys.stderr)
        return 2
    print(device.path, flush=True)
    logging.getLogger("ppdw_servo_bridge").info(
        "%s mock on %s (pty %s)%s",
        args.protocol,
        device.path,
        device.pty_path,
        f", logging to {args.log_csv}" if args.log_csv else "",
    )
    try:
        while not stop.wait(0.5):
            pass
    finally:
        device.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
