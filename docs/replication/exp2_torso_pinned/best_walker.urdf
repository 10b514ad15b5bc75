<?xml version="1.0"?>
<robot name="replicate_exp2_torso_pinned_seed5">
  <link name="hip">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><mass value="1.6894409937888197"/><inertia ixx="0.0066873706004140785" ixy="0" ixz="0" iyy="0.0066873706004140785" iyz="0" izz="0.002111801242236025"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry><material name="other"><color rgba="0.7 0.7 0.7 1"/></material></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="lower_torso">
    <inertial><origin xyz="0.027028519806308694 0.0 0.12715918809539473" rpy="0.0 0.2094395102393194 0.0"/><mass value="2.298136645962733"/><inertia ixx="0.01486128364389234" ixy="0" ixz="0" iyy="0.01486128364389234" iyz="0" izz="0.0038302277432712226"/></inertial>
    <visual><origin xyz="0.027028519806308694 0.0 0.12715918809539473" rpy="0.0 0.2094395102393194 0.0"/><geometry><box size="0.1 0.1 0.26"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="0.027028519806308694 0.0 0.12715918809539473" rpy="0.0 0.2094395102393194 0.0"/><geometry><box size="0.1 0.1 0.26"/></geometry></collision>
  </link>
  <link name="upper_torso">
    <inertial><origin xyz="0.03637467411204054 0.0 0.24632881090778413" rpy="0.0 0.14660765716752389 0.0"/><mass value="2.298136645962733"/><inertia ixx="0.04941070393374741" ixy="0" ixz="0" iyy="0.04941070393374741" iyz="0" izz="0.0038302277432712226"/></inertial>
    <visual><origin xyz="0.03637467411204054 0.0 0.24632881090778413" rpy="0.0 0.14660765716752389 0.0"/><geometry><box size="0.1 0.1 0.498"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="0.03637467411204054 0.0 0.24632881090778413" rpy="0.0 0.14660765716752389 0.0"/><geometry><box size="0.1 0.1 0.498"/></geometry></collision>
  </link>
  <link name="thigh_l">
    <inertial><origin xyz="-0.16912864590438595 0.0 -0.10486420330383883" rpy="0.0 1.0157816246606999 0.0"/><mass value="0.7701863354037268"/><inertia ixx="0.010808538302277437" ixy="0" ixz="0" iyy="0.010808538302277437" iyz="0" izz="0.001283643892339545"/></inertial>
    <visual><origin xyz="-0.16912864590438595 0.0 -0.10486420330383883" rpy="0.0 1.0157816246606999 0.0"/><geometry><box size="0.1 0.1 0.398"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.16912864590438595 0.0 -0.10486420330383883" rpy="0.0 1.0157816246606999 0.0"/><geometry><box size="0.1 0.1 0.398"/></geometry></collision>
  </link>
  <link name="shin_l">
    <inertial><origin xyz="0.16354098513074927 0.0 -0.09671786899257051" rpy="0.0 -1.0367255756846316 0.0"/><mass value="4.223602484472049"/><inertia ixx="0.05434368530020703" ixy="0" ixz="0" iyy="0.05434368530020703" iyz="0" izz="0.007039337474120083"/></inertial>
    <visual><origin xyz="0.16354098513074927 0.0 -0.09671786899257051" rpy="0.0 -1.0367255756846316 0.0"/><geometry><box size="0.1 0.1 0.38"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.16354098513074927 0.0 -0.09671786899257051" rpy="0.0 -1.0367255756846316 0.0"/><geometry><box size="0.1 0.1 0.38"/></geometry></collision>
  </link>
  <link name="foot_l">
    <inertial><origin xyz="0.009928697265869516 0.19200000000000003 -0.022943865642099548" rpy="0.0 -0.4084070449666731 0.0"/><mass value="1.8633540372670807"/><inertia ixx="0.01791863354037267" ixy="0" ixz="0" iyy="0.03498198757763975" iyz="0" izz="0.05212422360248447"/></inertial>
    <visual><origin xyz="0.009928697265869516 0.19200000000000003 -0.022943865642099548" rpy="0.0 -0.4084070449666731 0.0"/><geometry><box size="0.472 0.33599999999999997 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.009928697265869516 0.19200000000000003 -0.022943865642099548" rpy="0.0 -0.4084070449666731 0.0"/><geometry><box size="0.472 0.33599999999999997 0.05"/></geometry></collision>
  </link>
  <link name="thigh_r">
    <inertial><origin xyz="-0.16912864590438595 0.0 -0.10486420330383883" rpy="0.0 1.0157816246606999 0.0"/><mass value="0.7701863354037268"/><inertia ixx="0.010808538302277437" ixy="0" ixz="0" iyy="0.010808538302277437" iyz="0" izz="0.001283643892339545"/></inertial>
    <visual><origin xyz="-0.16912864590438595 0.0 -0.10486420330383883" rpy="0.0 1.0157816246606999 0.0"/><geometry><box size="0.1 0.1 0.398"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.16912864590438595 0.0 -0.10486420330383883" rpy="0.0 1.0157816246606999 0.0"/><geometry><box size="0.1 0.1 0.398"/></geometry></collision>
  </link>
  <link name="shin_r">
    <inertial><origin xyz="0.16354098513074927 0.0 -0.09671786899257051" rpy="0.0 -1.0367255756846316 0.0"/><mass value="4.223602484472049"/><inertia ixx="0.05434368530020703" ixy="0" ixz="0" iyy="0.05434368530020703" iyz="0" izz="0.007039337474120083"/></inertial>
    <visual><origin xyz="0.16354098513074927 0.0 -0.09671786899257051" rpy="0.0 -1.0367255756846316 0.0"/><geometry><box size="0.1 0.1 0.38"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.16354098513074927 0.0 -0.09671786899257051" rpy="0.0 -1.0367255756846316 0.0"/><geometry><box size="0.1 0.1 0.38"/></geometry></collision>
  </link>
  <link name="foot_r">
    <inertial><origin xyz="0.009928697265869516 -0.19200000000000003 -0.022943865642099548" rpy="0.0 -0.4084070449666731 0.0"/><mass value="1.8633540372670807"/><inertia ixx="0.01791863354037267" ixy="0" ixz="0" iyy="0.03498198757763975" iyz="0" izz="0.05212422360248447"/></inertial>
    <visual><origin xyz="0.009928697265869516 -0.19200000000000003 -0.022943865642099548" rpy="0.0 -0.4084070449666731 0.0"/><geometry><box size="0.472 0.33599999999999997 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.009928697265869516 -0.19200000000000003 -0.022943865642099548" rpy="0.0 -0.4084070449666731 0.0"/><geometry><box size="0.472 0.33599999999999997 0.05"/></geometry></collision>
  </link>
  <joint name="upper_hip" type="revolute">
    <parent link="hip"/><child link="lower_torso"/><origin xyz="0.0 0.0 0.050000000000000044" rpy="0 0 0"/>
    <axis xyz="0.7979161325811016 0.4097407167308359 -0.4420886680516914"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="torso" type="revolute">
    <parent link="lower_torso"/><child link="upper_torso"/><origin xyz="0.05405703961261739 0.0 0.25431837619078945" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_l" type="revolute">
    <parent link="hip"/><child link="thigh_l"/><origin xyz="0.0 0.1 0.0" rpy="0 0 0"/>
    <axis xyz="0.5862175678689002 0.525574371192807 0.6165391662069466"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/><child link="shin_l"/><origin xyz="-0.3382572918087719 0.0 -0.20972840660767766" rpy="0 0 0"/>
    <axis xyz="-0.793008442648804 0.46647555449929645 0.391839465779409"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="shin_l"/><child link="foot_l"/><origin xyz="0.32708197026149854 0.0 -0.19343573798514113" rpy="0 0 0"/>
    <axis xyz="0.48060639927021315 0.6408085323602843 -0.5986500762839498"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_r" type="revolute">
    <parent link="hip"/><child link="thigh_r"/><origin xyz="0.0 -0.1 0.0" rpy="0 0 0"/>
    <axis xyz="-0.5862175678689002 0.525574371192807 -0.6165391662069466"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/><child link="shin_r"/><origin xyz="-0.3382572918087719 0.0 -0.20972840660767766" rpy="0 0 0"/>
    <axis xyz="0.793008442648804 0.46647555449929645 -0.391839465779409"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shin_r"/><child link="foot_r"/><origin xyz="0.32708197026149854 0.0 -0.19343573798514113" rpy="0 0 0"/>
    <axis xyz="-0.48060639927021315 0.6408085323602843 0.5986500762839498"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
</robot>
