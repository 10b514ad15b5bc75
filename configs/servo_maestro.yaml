# ppdw_servo_bridge: the one-motor (torso-actuated) bottle walker on a Pololu Maestro.
#   bridge --ros-args --params-file configs/servo_maestro.yaml [-p port:=/dev/ttyACM0]
# Calibrate center_us and us_per_rad for your servo first (docs/servo.md: "Wiring and calibration").
bridge:
  ros__parameters:
    port: /dev/ttyACM0          # Maestro Command Port in "USB Dual Port" mode (any pyserial URL works)
    baud: 115200                # ignored by the USB Command Port; used on a TTL UART
    protocol: maestro           # maestro | maestro_pololu | ssc32
    device_number: 12           # maestro_pololu only (Maestro default 12)
    crc: false                  # true only if "Enable CRC" is ticked in Maestro Control Center
    timeout_s: 0.5              # watchdog: no command for this long -> safe pose
    max_send_rate_hz: 100.0
    state_rate_hz: 20.0
    readback: true              # joint_states from Get Position
    diagnostics_rate_hz: 1.0    # Get Errors polling, diagnostics
    hardware_timeout_s: 0.0     # set to the Maestro's Serial Settings "Timeout" if you enable it there
    joints: [torso]
    torso:
      channel: 0
      center_us: 1500.0         # pulse at 0 rad
      us_per_rad: 636.6         # ~1000 us per 90 degrees; negative to reverse
      min_us: 1000.0
      max_us: 2000.0
      safe_rad: 0.0             # pose on watchdog/stop/shutdown; "off" (quoted) stops the pulses
      speed_us_s: 0.0           # 0 = unlimited
      acceleration: 0           # 0-255, 0 = unlimited
