<?xml version="1.0"?>
<robot name="replicate_exp2_seed16">
  <link name="hip">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><mass value="0.8117249154453214"/><inertia ixx="0.003213077790304398" ixy="0" ixz="0" iyy="0.003213077790304398" iyz="0" izz="0.001014656144306652"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry><material name="other"><color rgba="0.7 0.7 0.7 1"/></material></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="lower_torso">
    <inertial><origin xyz="0.1409857954902827 0.0 0.10701404333064035" rpy="0.0 0.9215338450530058 0.0"/><mass value="0.8229988726042842"/><inertia ixx="0.009280409620443443" ixy="0" ixz="0" iyy="0.009280409620443443" iyz="0" izz="0.0013716647876738071"/></inertial>
    <visual><origin xyz="0.1409857954902827 0.0 0.10701404333064035" rpy="0.0 0.9215338450530058 0.0"/><geometry><box size="0.1 0.1 0.354"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="0.1409857954902827 0.0 0.10701404333064035" rpy="0.0 0.9215338450530058 0.0"/><geometry><box size="0.1 0.1 0.354"/></geometry></collision>
  </link>
  <link name="upper_torso">
    <inertial><origin xyz="0.018712052173598337 0.0 0.0880332840660425" rpy="0.0 0.2094395102393194 0.0"/><mass value="0.8229988726042842"/><inertia ixx="0.002907929349868471" ixy="0" ixz="0" iyy="0.002907929349868471" iyz="0" izz="0.0013716647876738071"/></inertial>
    <visual><origin xyz="0.018712052173598337 0.0 0.0880332840660425" rpy="0.0 0.2094395102393194 0.0"/><geometry><box size="0.1 0.1 0.18000000000000002"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="0.018712052173598337 0.0 0.0880332840660425" rpy="0.0 0.2094395102393194 0.0"/><geometry><box size="0.1 0.1 0.18000000000000002"/></geometry></collision>
  </link>
  <link name="thigh_l">
    <inertial><origin xyz="0.07597400530360365 0.0 -0.19791905041740676" rpy="0.0 -0.36651914291880916 0.0"/><mass value="0.9019165727170239"/><inertia ixx="0.014263509958662164" ixy="0" ixz="0" iyy="0.014263509958662164" iyz="0" izz="0.0015031942878617067"/></inertial>
    <visual><origin xyz="0.07597400530360365 0.0 -0.19791905041740676" rpy="0.0 -0.36651914291880916 0.0"/><geometry><box size="0.1 0.1 0.42400000000000004"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.07597400530360365 0.0 -0.19791905041740676" rpy="0.0 -0.36651914291880916 0.0"/><geometry><box size="0.1 0.1 0.42400000000000004"/></geometry></collision>
  </link>
  <link name="shin_l">
    <inertial><origin xyz="0.022473619602545486 0.0 -0.21382220750417874" rpy="0.0 -0.1047197551196597 0.0"/><mass value="4.058624577226607"/><inertia ixx="0.0659188275084555" ixy="0" ixz="0" iyy="0.0659188275084555" iyz="0" izz="0.00676437429537768"/></inertial>
    <visual><origin xyz="0.022473619602545486 0.0 -0.21382220750417874" rpy="0.0 -0.1047197551196597 0.0"/><geometry><box size="0.1 0.1 0.43000000000000005"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.022473619602545486 0.0 -0.21382220750417874" rpy="0.0 -0.1047197551196597 0.0"/><geometry><box size="0.1 0.1 0.43000000000000005"/></geometry></collision>
  </link>
  <link name="foot_l">
    <inertial><origin xyz="0.0007852689769532184 0.10200000000000001 -0.024987664009143318" rpy="0.0 -0.031415926535897976 0.0"/><mass value="3.810597519729425"/><inertia ixx="0.06395960916948518" ixy="0" ixz="0" iyy="0.0495898459225855" iyz="0" izz="0.11196170612551676"/></inertial>
    <visual><origin xyz="0.0007852689769532184 0.10200000000000001 -0.024987664009143318" rpy="0.0 -0.031415926535897976 0.0"/><geometry><box size="0.392 0.44600000000000006 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.0007852689769532184 0.10200000000000001 -0.024987664009143318" rpy="0.0 -0.031415926535897976 0.0"/><geometry><box size="0.392 0.44600000000000006 0.05"/></geometry></collision>
  </link>
  <link name="thigh_r">
    <inertial><origin xyz="0.07597400530360365 0.0 -0.19791905041740676" rpy="0.0 -0.36651914291880916 0.0"/><mass value="0.9019165727170239"/><inertia ixx="0.014263509958662164" ixy="0" ixz="0" iyy="0.014263509958662164" iyz="0" izz="0.0015031942878617067"/></inertial>
    <visual><origin xyz="0.07597400530360365 0.0 -0.19791905041740676" rpy="0.0 -0.36651914291880916 0.0"/><geometry><box size="0.1 0.1 0.42400000000000004"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.07597400530360365 0.0 -0.19791905041740676" rpy="0.0 -0.36651914291880916 0.0"/><geometry><box size="0.1 0.1 0.42400000000000004"/></geometry></collision>
  </link>
  <link name="shin_r">
    <inertial><origin xyz="0.022473619602545486 0.0 -0.21382220750417874" rpy="0.0 -0.1047197551196597 0.0"/><mass value="4.058624577226607"/><inertia ixx="0.0659188275084555" ixy="0" ixz="0" iyy="0.0659188275084555" iyz="0" izz="0.00676437429537768"/></inertial>
    <visual><origin xyz="0.022473619602545486 0.0 -0.21382220750417874" rpy="0.0 -0.1047197551196597 0.0"/><geometry><box size="0.1 0.1 0.43000000000000005"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.022473619602545486 0.0 -0.21382220750417874" rpy="0.0 -0.1047197551196597 0.0"/><geometry><box size="0.1 0.1 0.43000000000000005"/></geometry></collision>
  </link>
  <link name="foot_r">
    <inertial><origin xyz="0.0007852689769532184 -0.10200000000000001 -0.024987664009143318" rpy="0.0 -0.031415926535897976 0.0"/><mass value="3.810597519729425"/><inertia ixx="0.06395960916948518" ixy="0" ixz="0" iyy="0.0495898459225855" iyz="0" izz="0.11196170612551676"/></inertial>
    <visual><origin xyz="0.0007852689769532184 -0.10200000000000001 -0.024987664009143318" rpy="0.0 -0.031415926535897976 0.0"/><geometry><box size="0.392 0.44600000000000006 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.0007852689769532184 -0.10200000000000001 -0.024987664009143318" rpy="0.0 -0.031415926535897976 0.0"/><geometry><box size="0.392 0.44600000000000006 0.05"/></geometry></collision>
  </link>
  <joint name="upper_hip" type="revolute">
    <parent link="hip"/><child link="lower_torso"/><origin xyz="0.0 0.0 0.050000000000000044" rpy="0 0 0"/>
    <axis xyz="-0.7052968822684714 -0.4584429734745064 -0.5407276097391613"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="torso" type="revolute">
    <parent link="lower_torso"/><child link="upper_torso"/><origin xyz="0.2819715909805654 0.0 0.2140280866612807" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_l" type="revolute">
    <parent link="hip"/><child link="thigh_l"/><origin xyz="0.0 0.1 0.0" rpy="0 0 0"/>
    <axis xyz="0.6424475492234247 0.32836208071419487 -0.6924156919408022"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/><child link="shin_l"/><origin xyz="0.1519480106072073 0.0 -0.3958381008348136" rpy="0 0 0"/>
    <axis xyz="-0.9771763639228009 -0.2124296443310439 0.0"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="shin_l"/><child link="foot_l"/><origin xyz="0.04494723920509097 0.0 -0.42764441500835754" rpy="0 0 0"/>
    <axis xyz="0.6251239797106467 -0.13516194155905878 0.7687335426171468"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_r" type="revolute">
    <parent link="hip"/><child link="thigh_r"/><origin xyz="0.0 -0.1 0.0" rpy="0 0 0"/>
    <axis xyz="-0.6424475492234247 0.32836208071419487 0.6924156919408022"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/><child link="shin_r"/><origin xyz="0.1519480106072073 0.0 -0.3958381008348136" rpy="0 0 0"/>
    <axis xyz="0.9771763639228009 -0.2124296443310439 -0.0"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shin_r"/><child link="foot_r"/><origin xyz="0.04494723920509097 0.0 -0.42764441500835754" rpy="0 0 0"/>
    <axis xyz="-0.6251239797106467 -0.13516194155905878 -0.7687335426171468"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
</robot>
