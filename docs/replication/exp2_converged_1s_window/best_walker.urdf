<?xml version="1.0"?>
<robot name="replicate_exp2_converged_seed1">
  <link name="hip">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><mass value="2.537764350453172"/><inertia ixx="0.010045317220543807" ixy="0" ixz="0" iyy="0.010045317220543807" iyz="0" izz="0.0031722054380664655"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry><material name="other"><color rgba="0.7 0.7 0.7 1"/></material></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="lower_torso">
    <inertial><origin xyz="-0.07419276379897612 0.0 0.10674939718738152" rpy="0.0 -0.6073745796940265 0.0"/><mass value="0.41289023162134947"/><inertia ixx="0.00267002349781806" ixy="0" ixz="0" iyy="0.00267002349781806" iyz="0" izz="0.0006881503860355826"/></inertial>
    <visual><origin xyz="-0.07419276379897612 0.0 0.10674939718738152" rpy="0.0 -0.6073745796940265 0.0"/><geometry><box size="0.1 0.1 0.26"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="-0.07419276379897612 0.0 0.10674939718738152" rpy="0.0 -0.6073745796940265 0.0"/><geometry><box size="0.1 0.1 0.26"/></geometry></collision>
  </link>
  <link name="upper_torso">
    <inertial><origin xyz="-0.002544271485328403 0.0 0.08096003138962438" rpy="0.0 -0.031415926535897976 0.0"/><mass value="0.41289023162134947"/><inertia ixx="0.001247066129573683" ixy="0" ixz="0" iyy="0.001247066129573683" iyz="0" izz="0.0006881503860355826"/></inertial>
    <visual><origin xyz="-0.002544271485328403 0.0 0.08096003138962438" rpy="0.0 -0.031415926535897976 0.0"/><geometry><box size="0.1 0.1 0.16200000000000003"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="-0.002544271485328403 0.0 0.08096003138962438" rpy="0.0 -0.031415926535897976 0.0"/><geometry><box size="0.1 0.1 0.16200000000000003"/></geometry></collision>
  </link>
  <link name="thigh_l">
    <inertial><origin xyz="-0.013768781059994776 0.0 -0.18749512171819815" rpy="0.0 0.07330382858376194 0.0"/><mass value="2.4974823766364547"/><inertia ixx="0.031504907687143334" ixy="0" ixz="0" iyy="0.031504907687143334" iyz="0" izz="0.004162470627727425"/></inertial>
    <visual><origin xyz="-0.013768781059994776 0.0 -0.18749512171819815" rpy="0.0 0.07330382858376194 0.0"/><geometry><box size="0.1 0.1 0.376"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.013768781059994776 0.0 -0.18749512171819815" rpy="0.0 0.07330382858376194 0.0"/><geometry><box size="0.1 0.1 0.376"/></geometry></collision>
  </link>
  <link name="shin_l">
    <inertial><origin xyz="-0.039843459020308114 0.0 -0.07621350781388447" rpy="0.0 0.48171087355043496 0.0"/><mass value="1.4501510574018126"/><inertia ixx="0.004783564954682779" ixy="0" ixz="0" iyy="0.004783564954682779" iyz="0" izz="0.0024169184290030216"/></inertial>
    <visual><origin xyz="-0.039843459020308114 0.0 -0.07621350781388447" rpy="0.0 0.48171087355043496 0.0"/><geometry><box size="0.1 0.1 0.172"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.039843459020308114 0.0 -0.07621350781388447" rpy="0.0 0.48171087355043496 0.0"/><geometry><box size="0.1 0.1 0.172"/></geometry></collision>
  </link>
  <link name="foot_l">
    <inertial><origin xyz="0.005708771752766392 0.132 -0.024339472571829" rpy="0.0 -0.2303834612632515 0.0"/><mass value="4.370594159113796"/><inertia ixx="0.07401018462571334" ixy="0" ixz="0" iyy="0.05574110104061764" iyz="0" izz="0.12793020476670022"/></inertial>
    <visual><origin xyz="0.005708771752766392 0.132 -0.024339472571829" rpy="0.0 -0.2303834612632515 0.0"/><geometry><box size="0.388 0.44800000000000006 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.005708771752766392 0.132 -0.024339472571829" rpy="0.0 -0.2303834612632515 0.0"/><geometry><box size="0.388 0.44800000000000006 0.05"/></geometry></collision>
  </link>
  <link name="thigh_r">
    <inertial><origin xyz="-0.013768781059994776 0.0 -0.18749512171819815" rpy="0.0 0.07330382858376194 0.0"/><mass value="2.4974823766364547"/><inertia ixx="0.031504907687143334" ixy="0" ixz="0" iyy="0.031504907687143334" iyz="0" izz="0.004162470627727425"/></inertial>
    <visual><origin xyz="-0.013768781059994776 0.0 -0.18749512171819815" rpy="0.0 0.07330382858376194 0.0"/><geometry><box size="0.1 0.1 0.376"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.013768781059994776 0.0 -0.18749512171819815" rpy="0.0 0.07330382858376194 0.0"/><geometry><box size="0.1 0.1 0.376"/></geometry></collision>
  </link>
  <link name="shin_r">
    <inertial><origin xyz="-0.039843459020308114 0.0 -0.07621350781388447" rpy="0.0 0.48171087355043496 0.0"/><mass value="1.4501510574018126"/><inertia ixx="0.004783564954682779" ixy="0" ixz="0" iyy="0.004783564954682779" iyz="0" izz="0.0024169184290030216"/></inertial>
    <visual><origin xyz="-0.039843459020308114 0.0 -0.07621350781388447" rpy="0.0 0.48171087355043496 0.0"/><geometry><box size="0.1 0.1 0.172"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.039843459020308114 0.0 -0.07621350781388447" rpy="0.0 0.48171087355043496 0.0"/><geometry><box size="0.1 0.1 0.172"/></geometry></collision>
  </link>
  <link name="foot_r">
    <inertial><origin xyz="0.005708771752766392 -0.132 -0.024339472571829" rpy="0.0 -0.2303834612632515 0.0"/><mass value="4.370594159113796"/><inertia ixx="0.07401018462571334" ixy="0" ixz="0" iyy="0.05574110104061764" iyz="0" izz="0.12793020476670022"/></inertial>
    <visual><origin xyz="0.005708771752766392 -0.132 -0.024339472571829" rpy="0.0 -0.2303834612632515 0.0"/><geometry><box size="0.388 0.44800000000000006 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.005708771752766392 -0.132 -0.024339472571829" rpy="0.0 -0.2303834612632515 0.0"/><geometry><box size="0.388 0.44800000000000006 0.05"/></geometry></collision>
  </link>
  <joint name="upper_hip" type="revolute">
    <parent link="hip"/><child link="lower_torso"/><origin xyz="0.0 0.0 0.050000000000000044" rpy="0 0 0"/>
    <axis xyz="0.13959885469416083 0.02538160994439288 -0.9898827878313214"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="torso" type="revolute">
    <parent link="lower_torso"/><child link="upper_torso"/><origin xyz="-0.14838552759795223 0.0 0.21349879437476293" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_l" type="revolute">
    <parent link="hip"/><child link="thigh_l"/><origin xyz="0.0 0.1 0.0" rpy="0 0 0"/>
    <axis xyz="0.6092076990801714 0.5076730825668095 -0.6092076990801715"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/><child link="shin_l"/><origin xyz="-0.02753756211998955 0.0 -0.37499024343639625" rpy="0 0 0"/>
    <axis xyz="-0.6783581086085131 -0.4301783127761303 0.5956315099977189"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="shin_l"/><child link="foot_l"/><origin xyz="-0.07968691804061621 0.0 -0.1524270156277689" rpy="0 0 0"/>
    <axis xyz="-0.6192436086575486 0.6059265418046981 0.49939000698189395"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_r" type="revolute">
    <parent link="hip"/><child link="thigh_r"/><origin xyz="0.0 -0.1 0.0" rpy="0 0 0"/>
    <axis xyz="-0.6092076990801714 0.5076730825668095 0.6092076990801715"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/><child link="shin_r"/><origin xyz="-0.02753756211998955 0.0 -0.37499024343639625" rpy="0 0 0"/>
    <axis xyz="0.6783581086085131 -0.4301783127761303 -0.5956315099977189"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shin_r"/><child link="foot_r"/><origin xyz="-0.07968691804061621 0.0 -0.1524270156277689" rpy="0 0 0"/>
    <axis xyz="0.6192436086575486 0.6059265418046981 -0.49939000698189395"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
</robot>
