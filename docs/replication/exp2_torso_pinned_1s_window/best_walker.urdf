<?xml version="1.0"?>
<robot name="replicate_exp2_torso_pinned_seed5">
  <link name="hip">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><mass value="1.4184397163120568"/><inertia ixx="0.005614657210401892" ixy="0" ixz="0" iyy="0.005614657210401892" iyz="0" izz="0.001773049645390071"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry><material name="other"><color rgba="0.7 0.7 0.7 1"/></material></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="lower_torso">
    <inertial><origin xyz="0.11737840258491182 0.0 0.08341648881734576" rpy="0.0 0.9529497715889039 0.0"/><mass value="2.567375886524823"/><inertia ixx="0.019885182033096936" ixy="0" ixz="0" iyy="0.019885182033096936" iyz="0" izz="0.004278959810874706"/></inertial>
    <visual><origin xyz="0.11737840258491182 0.0 0.08341648881734576" rpy="0.0 0.9529497715889039 0.0"/><geometry><box size="0.1 0.1 0.28800000000000003"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="0.11737840258491182 0.0 0.08341648881734576" rpy="0.0 0.9529497715889039 0.0"/><geometry><box size="0.1 0.1 0.28800000000000003"/></geometry></collision>
  </link>
  <link name="upper_torso">
    <inertial><origin xyz="0.09094686695536483 0.0 0.21016580928163175" rpy="0.0 0.40840704496667324 0.0"/><mass value="2.567375886524823"/><inertia ixx="0.04701806619385345" ixy="0" ixz="0" iyy="0.04701806619385345" iyz="0" izz="0.004278959810874706"/></inertial>
    <visual><origin xyz="0.09094686695536483 0.0 0.21016580928163175" rpy="0.0 0.40840704496667324 0.0"/><geometry><box size="0.1 0.1 0.4580000000000001"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="0.09094686695536483 0.0 0.21016580928163175" rpy="0.0 0.40840704496667324 0.0"/><geometry><box size="0.1 0.1 0.4580000000000001"/></geometry></collision>
  </link>
  <link name="thigh_l">
    <inertial><origin xyz="0.02600014687606532 0.0 -0.10585363651015034" rpy="0.0 -0.24085543677521748 0.0"/><mass value="2.3829787234042556"/><inertia ixx="0.011423205673758869" ixy="0" ixz="0" iyy="0.011423205673758869" iyz="0" izz="0.00397163120567376"/></inertial>
    <visual><origin xyz="0.02600014687606532 0.0 -0.10585363651015034" rpy="0.0 -0.24085543677521748 0.0"/><geometry><box size="0.1 0.1 0.21800000000000003"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.02600014687606532 0.0 -0.10585363651015034" rpy="0.0 -0.24085543677521748 0.0"/><geometry><box size="0.1 0.1 0.21800000000000003"/></geometry></collision>
  </link>
  <link name="shin_l">
    <inertial><origin xyz="0.045638019401423535 0.0 -0.04196631012032498" rpy="0.0 -0.8272860654453122 0.0"/><mass value="1.021276595744681"/><inertia ixx="0.002159659574468086" ixy="0" ixz="0" iyy="0.002159659574468086" iyz="0" izz="0.0017021276595744685"/></inertial>
    <visual><origin xyz="0.045638019401423535 0.0 -0.04196631012032498" rpy="0.0 -0.8272860654453122 0.0"/><geometry><box size="0.1 0.1 0.124"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.045638019401423535 0.0 -0.04196631012032498" rpy="0.0 -0.8272860654453122 0.0"/><geometry><box size="0.1 0.1 0.124"/></geometry></collision>
  </link>
  <link name="foot_l">
    <inertial><origin xyz="-0.0013083989060735934 0.17500000000000002 -0.024965738368864343" rpy="0.0 0.05235987755982996 0.0"/><mass value="3.319148936170213"/><inertia ixx="0.0582057021276596" ixy="0" ixz="0" iyy="0.017429957446808513" iyz="0" izz="0.07425268085106386"/></inertial>
    <visual><origin xyz="-0.0013083989060735934 0.17500000000000002 -0.024965738368864343" rpy="0.0 0.05235987755982996 0.0"/><geometry><box size="0.246 0.45600000000000007 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="-0.0013083989060735934 0.17500000000000002 -0.024965738368864343" rpy="0.0 0.05235987755982996 0.0"/><geometry><box size="0.246 0.45600000000000007 0.05"/></geometry></collision>
  </link>
  <link name="thigh_r">
    <inertial><origin xyz="0.02600014687606532 0.0 -0.10585363651015034" rpy="0.0 -0.24085543677521748 0.0"/><mass value="2.3829787234042556"/><inertia ixx="0.011423205673758869" ixy="0" ixz="0" iyy="0.011423205673758869" iyz="0" izz="0.00397163120567376"/></inertial>
    <visual><origin xyz="0.02600014687606532 0.0 -0.10585363651015034" rpy="0.0 -0.24085543677521748 0.0"/><geometry><box size="0.1 0.1 0.21800000000000003"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.02600014687606532 0.0 -0.10585363651015034" rpy="0.0 -0.24085543677521748 0.0"/><geometry><box size="0.1 0.1 0.21800000000000003"/></geometry></collision>
  </link>
  <link name="shin_r">
    <inertial><origin xyz="0.045638019401423535 0.0 -0.04196631012032498" rpy="0.0 -0.8272860654453122 0.0"/><mass value="1.021276595744681"/><inertia ixx="0.002159659574468086" ixy="0" ixz="0" iyy="0.002159659574468086" iyz="0" izz="0.0017021276595744685"/></inertial>
    <visual><origin xyz="0.045638019401423535 0.0 -0.04196631012032498" rpy="0.0 -0.8272860654453122 0.0"/><geometry><box size="0.1 0.1 0.124"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.045638019401423535 0.0 -0.04196631012032498" rpy="0.0 -0.8272860654453122 0.0"/><geometry><box size="0.1 0.1 0.124"/></geometry></collision>
  </link>
  <link name="foot_r">
    <inertial><origin xyz="-0.0013083989060735934 -0.17500000000000002 -0.024965738368864343" rpy="0.0 0.05235987755982996 0.0"/><mass value="3.319148936170213"/><inertia ixx="0.0582057021276596" ixy="0" ixz="0" iyy="0.017429957446808513" iyz="0" izz="0.07425268085106386"/></inertial>
    <visual><origin xyz="-0.0013083989060735934 -0.17500000000000002 -0.024965738368864343" rpy="0.0 0.05235987755982996 0.0"/><geometry><box size="0.246 0.45600000000000007 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="-0.0013083989060735934 -0.17500000000000002 -0.024965738368864343" rpy="0.0 0.05235987755982996 0.0"/><geometry><box size="0.246 0.45600000000000007 0.05"/></geometry></collision>
  </link>
  <joint name="upper_hip" type="revolute">
    <parent link="hip"/><child link="lower_torso"/><origin xyz="0.0 0.0 0.04999999999999999" rpy="0 0 0"/>
    <axis xyz="0.48640634024723234 0.5331761806556199 -0.6921936380441382"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="torso" type="revolute">
    <parent link="lower_torso"/><child link="upper_torso"/><origin xyz="0.23475680516982364 0.0 0.16683297763469146" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_l" type="revolute">
    <parent link="hip"/><child link="thigh_l"/><origin xyz="0.0 0.1 0.0" rpy="0 0 0"/>
    <axis xyz="0.9400655862368821 -0.07075762477051806 -0.33357165963244206"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/><child link="shin_l"/><origin xyz="0.05200029375213064 0.0 -0.21170727302030068" rpy="0 0 0"/>
    <axis xyz="0.4214264417588069 -0.8428528835176136 -0.334662174337876"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="shin_l"/><child link="foot_l"/><origin xyz="0.09127603880284704 0.0 -0.08393262024064996" rpy="0 0 0"/>
    <axis xyz="-0.6075574401149956 0.47419117277267964 -0.6371943884132881"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_r" type="revolute">
    <parent link="hip"/><child link="thigh_r"/><origin xyz="0.0 -0.1 0.0" rpy="0 0 0"/>
    <axis xyz="-0.9400655862368821 -0.07075762477051806 0.33357165963244206"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/><child link="shin_r"/><origin xyz="0.05200029375213064 0.0 -0.21170727302030068" rpy="0 0 0"/>
    <axis xyz="-0.4214264417588069 -0.8428528835176136 0.334662174337876"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shin_r"/><child link="foot_r"/><origin xyz="0.09127603880284704 0.0 -0.08393262024064996" rpy="0 0 0"/>
    <axis xyz="0.6075574401149956 0.47419117277267964 0.6371943884132881"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
</robot>
