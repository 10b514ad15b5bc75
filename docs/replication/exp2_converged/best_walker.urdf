<?xml version="1.0"?>
<robot name="replicate_exp2_converged_seed8">
  <link name="hip">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><mass value="2.290748898678414"/><inertia ixx="0.009067547723935391" ixy="0" ixz="0" iyy="0.009067547723935391" iyz="0" izz="0.002863436123348018"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry><material name="other"><color rgba="0.7 0.7 0.7 1"/></material></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="lower_torso">
    <inertial><origin xyz="0.06067627457812105 0.0 0.04408389392193546" rpy="0.0 0.9424777960769376 0.0"/><mass value="1.327879169288861"/><inertia ixx="0.0035963394168239994" ixy="0" ixz="0" iyy="0.0035963394168239994" iyz="0" izz="0.0022131319488147686"/></inertial>
    <visual><origin xyz="0.06067627457812105 0.0 0.04408389392193546" rpy="0.0 0.9424777960769376 0.0"/><geometry><box size="0.1 0.1 0.15000000000000002"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="0.06067627457812105 0.0 0.04408389392193546" rpy="0.0 0.9424777960769376 0.0"/><geometry><box size="0.1 0.1 0.15000000000000002"/></geometry></collision>
  </link>
  <link name="upper_torso">
    <inertial><origin xyz="-0.02601654892627954 0.0 0.0830189085809161" rpy="0.0 -0.3036872898470133 0.0"/><mass value="1.327879169288861"/><inertia ixx="0.00445680511852318" ixy="0" ixz="0" iyy="0.00445680511852318" iyz="0" izz="0.0022131319488147686"/></inertial>
    <visual><origin xyz="-0.02601654892627954 0.0 0.0830189085809161" rpy="0.0 -0.3036872898470133 0.0"/><geometry><box size="0.1 0.1 0.174"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="-0.02601654892627954 0.0 0.0830189085809161" rpy="0.0 -0.3036872898470133 0.0"/><geometry><box size="0.1 0.1 0.174"/></geometry></collision>
  </link>
  <link name="thigh_l">
    <inertial><origin xyz="-0.16661352098335566 0.0 -0.18504306154387118" rpy="0.0 0.7330382858376183 0.0"/><mass value="2.353681560730019"/><inertia ixx="0.05060493811621566" ixy="0" ixz="0" iyy="0.05060493811621566" iyz="0" izz="0.003922802601216699"/></inertial>
    <visual><origin xyz="-0.16661352098335566 0.0 -0.18504306154387118" rpy="0.0 0.7330382858376183 0.0"/><geometry><box size="0.1 0.1 0.498"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.16661352098335566 0.0 -0.18504306154387118" rpy="0.0 0.7330382858376183 0.0"/><geometry><box size="0.1 0.1 0.498"/></geometry></collision>
  </link>
  <link name="shin_l">
    <inertial><origin xyz="0.07268359359517867 0.0 -0.15035323482416635" rpy="0.0 -0.4502949470145369 0.0"/><mass value="2.5173064820641917"/><inertia ixx="0.02549947556114957" ixy="0" ixz="0" iyy="0.02549947556114957" iyz="0" izz="0.00419551080344032"/></inertial>
    <visual><origin xyz="0.07268359359517867 0.0 -0.15035323482416635" rpy="0.0 -0.4502949470145369 0.0"/><geometry><box size="0.1 0.1 0.33399999999999996"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.07268359359517867 0.0 -0.15035323482416635" rpy="0.0 -0.4502949470145369 0.0"/><geometry><box size="0.1 0.1 0.33399999999999996"/></geometry></collision>
  </link>
  <link name="foot_l">
    <inertial><origin xyz="0.004169218667902569 0.158 -0.02464990092676267" rpy="0.0 -0.16755160819145565 0.0"/><mass value="2.655758338577722"/><inertia ixx="0.03775603104677996" ixy="0" ixz="0" iyy="0.050277046360394394" iyz="0" izz="0.08692651143276697"/></inertial>
    <visual><origin xyz="0.004169218667902569 0.158 -0.02464990092676267" rpy="0.0 -0.16755160819145565 0.0"/><geometry><box size="0.4740000000000001 0.41000000000000003 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.004169218667902569 0.158 -0.02464990092676267" rpy="0.0 -0.16755160819145565 0.0"/><geometry><box size="0.4740000000000001 0.41000000000000003 0.05"/></geometry></collision>
  </link>
  <link name="thigh_r">
    <inertial><origin xyz="-0.16661352098335566 0.0 -0.18504306154387118" rpy="0.0 0.7330382858376183 0.0"/><mass value="2.353681560730019"/><inertia ixx="0.05060493811621566" ixy="0" ixz="0" iyy="0.05060493811621566" iyz="0" izz="0.003922802601216699"/></inertial>
    <visual><origin xyz="-0.16661352098335566 0.0 -0.18504306154387118" rpy="0.0 0.7330382858376183 0.0"/><geometry><box size="0.1 0.1 0.498"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.16661352098335566 0.0 -0.18504306154387118" rpy="0.0 0.7330382858376183 0.0"/><geometry><box size="0.1 0.1 0.498"/></geometry></collision>
  </link>
  <link name="shin_r">
    <inertial><origin xyz="0.07268359359517867 0.0 -0.15035323482416635" rpy="0.0 -0.4502949470145369 0.0"/><mass value="2.5173064820641917"/><inertia ixx="0.02549947556114957" ixy="0" ixz="0" iyy="0.02549947556114957" iyz="0" izz="0.00419551080344032"/></inertial>
    <visual><origin xyz="0.07268359359517867 0.0 -0.15035323482416635" rpy="0.0 -0.4502949470145369 0.0"/><geometry><box size="0.1 0.1 0.33399999999999996"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.07268359359517867 0.0 -0.15035323482416635" rpy="0.0 -0.4502949470145369 0.0"/><geometry><box size="0.1 0.1 0.33399999999999996"/></geometry></collision>
  </link>
  <link name="foot_r">
    <inertial><origin xyz="0.004169218667902569 -0.158 -0.02464990092676267" rpy="0.0 -0.16755160819145565 0.0"/><mass value="2.655758338577722"/><inertia ixx="0.03775603104677996" ixy="0" ixz="0" iyy="0.050277046360394394" iyz="0" izz="0.08692651143276697"/></inertial>
    <visual><origin xyz="0.004169218667902569 -0.158 -0.02464990092676267" rpy="0.0 -0.16755160819145565 0.0"/><geometry><box size="0.4740000000000001 0.41000000000000003 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.004169218667902569 -0.158 -0.02464990092676267" rpy="0.0 -0.16755160819145565 0.0"/><geometry><box size="0.4740000000000001 0.41000000000000003 0.05"/></geometry></collision>
  </link>
  <joint name="upper_hip" type="revolute">
    <parent link="hip"/><child link="lower_torso"/><origin xyz="0.0 0.0 0.050000000000000044" rpy="0 0 0"/>
    <axis xyz="-0.6347849545274598 -0.5065455697744375 -0.5834892006262509"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="torso" type="revolute">
    <parent link="lower_torso"/><child link="upper_torso"/><origin xyz="0.1213525491562421 0.0 0.08816778784387092" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_l" type="revolute">
    <parent link="hip"/><child link="thigh_l"/><origin xyz="0.0 0.1 0.0" rpy="0 0 0"/>
    <axis xyz="0.2877176688242181 -0.8056094727078101 0.5178918038835927"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/><child link="shin_l"/><origin xyz="-0.3332270419667113 0.0 -0.3700861230877424" rpy="0 0 0"/>
    <axis xyz="-0.6061868555372512 0.7670119396593792 0.2103097253904748"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="shin_l"/><child link="foot_l"/><origin xyz="0.14536718719035732 0.0 -0.30070646964833264" rpy="0 0 0"/>
    <axis xyz="0.20652469388333547 -0.5808507015468812 -0.7873753954302168"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_r" type="revolute">
    <parent link="hip"/><child link="thigh_r"/><origin xyz="0.0 -0.1 0.0" rpy="0 0 0"/>
    <axis xyz="-0.2877176688242181 -0.8056094727078101 -0.5178918038835927"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/><child link="shin_r"/><origin xyz="-0.3332270419667113 0.0 -0.3700861230877424" rpy="0 0 0"/>
    <axis xyz="0.6061868555372512 0.7670119396593792 -0.2103097253904748"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shin_r"/><child link="foot_r"/><origin xyz="0.14536718719035732 0.0 -0.30070646964833264" rpy="0 0 0"/>
    <axis xyz="-0.20652469388333547 -0.5808507015468812 0.7873753954302168"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
</robot>
