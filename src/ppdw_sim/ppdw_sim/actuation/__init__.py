"""The joint physics the engines call, as pure math: the compliant joint's spring-damper
integration (joint_model) and the RC servo's position loop and torque-speed line (servo_model).
May import experiment/ and description/."""
