"""Mock servo controllers on a pseudo-terminal, to try the bridge without hardware.

* ``device``: the shared pieces (event log, servo channels, emulator base) and the pty runner.
* ``maestro``, ``ssc32``: the two emulators, built on the ``protocols`` codecs.

May import: ``protocols``; never ``bridge`` or ``nodes``.
"""
