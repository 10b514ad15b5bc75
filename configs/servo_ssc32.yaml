# ppdw_servo_bridge: the one-motor (torso-actuated) bottle walker on a Lynxmotion SSC-32U.
#   bridge --ros-args --params-file configs/servo_ssc32.yaml [-p port:=/dev/ttyUSB0]
bridge:
  ros__parameters:
    port: /dev/ttyUSB0          # the SSC-32U's FTDI USB serial port
    baud: 9600                  # SSC-32U default; 38400 and 115200 are selectable on the board
    protocol: ssc32
    timeout_s: 0.5
    max_send_rate_hz: 100.0     # at 9600 baud one "#0P1500\r" line takes ~9 ms: keep rates modest
    state_rate_hz: 10.0
    readback: true              # joint_states from QP (10 us resolution)
    diagnostics_rate_hz: 1.0
    joints: [torso]
    torso:
      channel: 0
      center_us: 1500.0
      us_per_rad: 636.6
      min_us: 1000.0
      max_us: 2000.0
      safe_rad: 0.0
      speed_us_s: 0.0           # S in the move line (ignored on the first move after connecting)
