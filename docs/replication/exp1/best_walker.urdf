<?xml version="1.0"?>
<robot name="replicate_exp1_seed6">
  <link name="hip">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><mass value="2.055837563451777"/><inertia ixx="0.008137690355329952" ixy="0" ixz="0" iyy="0.008137690355329952" iyz="0" izz="0.002569796954314722"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry><material name="other"><color rgba="0.7 0.7 0.7 1"/></material></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="lower_torso">
    <inertial><origin xyz="0.13278660251151567 0.0 0.16397779786742084" rpy="0.0 0.6806784082777884 0.0"/><mass value="0.34263959390862947"/><inertia ixx="0.005370418781725891" ixy="0" ixz="0" iyy="0.005370418781725891" iyz="0" izz="0.0005710659898477159"/></inertial>
    <visual><origin xyz="0.13278660251151567 0.0 0.16397779786742084" rpy="0.0 0.6806784082777884 0.0"/><geometry><box size="0.1 0.1 0.42200000000000004"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="0.13278660251151567 0.0 0.16397779786742084" rpy="0.0 0.6806784082777884 0.0"/><geometry><box size="0.1 0.1 0.42200000000000004"/></geometry></collision>
  </link>
  <link name="upper_torso">
    <inertial><origin xyz="-0.01983349091579334 0.0 0.11022990809255517" rpy="0.0 -0.17802358370342164 0.0"/><mass value="0.34263959390862947"/><inertia ixx="0.0017182233502538074" ixy="0" ixz="0" iyy="0.0017182233502538074" iyz="0" izz="0.0005710659898477159"/></inertial>
    <visual><origin xyz="-0.01983349091579334 0.0 0.11022990809255517" rpy="0.0 -0.17802358370342164 0.0"/><geometry><box size="0.1 0.1 0.224"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="-0.01983349091579334 0.0 0.11022990809255517" rpy="0.0 -0.17802358370342164 0.0"/><geometry><box size="0.1 0.1 0.224"/></geometry></collision>
  </link>
  <link name="thigh_l">
    <inertial><origin xyz="-0.009562575977257489 0.0 -0.053146562830339084" rpy="0.0 0.17802358370342142 0.0"/><mass value="1.3705583756345179"/><inertia ixx="0.002474314720812183" ixy="0" ixz="0" iyy="0.002474314720812183" iyz="0" izz="0.0022842639593908635"/></inertial>
    <visual><origin xyz="-0.009562575977257489 0.0 -0.053146562830339084" rpy="0.0 0.17802358370342142 0.0"/><geometry><box size="0.1 0.1 0.10800000000000001"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.009562575977257489 0.0 -0.053146562830339084" rpy="0.0 0.17802358370342142 0.0"/><geometry><box size="0.1 0.1 0.10800000000000001"/></geometry></collision>
  </link>
  <link name="shin_l">
    <inertial><origin xyz="-0.15159166580923808 0.0 -0.10071726196228864" rpy="0.0 0.9843656981248016 0.0"/><mass value="3.8832487309644668"/><inertia ixx="0.04611228426395939" ixy="0" ixz="0" iyy="0.04611228426395939" iyz="0" izz="0.0064720812182741125"/></inertial>
    <visual><origin xyz="-0.15159166580923808 0.0 -0.10071726196228864" rpy="0.0 0.9843656981248016 0.0"/><geometry><box size="0.1 0.1 0.364"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.15159166580923808 0.0 -0.10071726196228864" rpy="0.0 0.9843656981248016 0.0"/><geometry><box size="0.1 0.1 0.364"/></geometry></collision>
  </link>
  <link name="foot_l">
    <inertial><origin xyz="0.0002617946029061513 0.0030000000000000027 -0.024998629234137815" rpy="0.0 -0.010471975511965992 0.0"/><mass value="3.3756345177664975"/><inertia ixx="0.030966945854483938" ixy="0" ixz="0" iyy="0.05971047377326567" iyz="0" izz="0.08927090524534688"/></inertial>
    <visual><origin xyz="0.0002617946029061513 0.0030000000000000027 -0.024998629234137815" rpy="0.0 -0.010471975511965992 0.0"/><geometry><box size="0.4580000000000001 0.32800000000000007 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.0002617946029061513 0.0030000000000000027 -0.024998629234137815" rpy="0.0 -0.010471975511965992 0.0"/><geometry><box size="0.4580000000000001 0.32800000000000007 0.05"/></geometry></collision>
  </link>
  <link name="thigh_r">
    <inertial><origin xyz="-0.009562575977257489 0.0 -0.053146562830339084" rpy="0.0 0.17802358370342142 0.0"/><mass value="1.3705583756345179"/><inertia ixx="0.002474314720812183" ixy="0" ixz="0" iyy="0.002474314720812183" iyz="0" izz="0.0022842639593908635"/></inertial>
    <visual><origin xyz="-0.009562575977257489 0.0 -0.053146562830339084" rpy="0.0 0.17802358370342142 0.0"/><geometry><box size="0.1 0.1 0.10800000000000001"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.009562575977257489 0.0 -0.053146562830339084" rpy="0.0 0.17802358370342142 0.0"/><geometry><box size="0.1 0.1 0.10800000000000001"/></geometry></collision>
  </link>
  <link name="shin_r">
    <inertial><origin xyz="-0.15159166580923808 0.0 -0.10071726196228864" rpy="0.0 0.9843656981248016 0.0"/><mass value="3.8832487309644668"/><inertia ixx="0.04611228426395939" ixy="0" ixz="0" iyy="0.04611228426395939" iyz="0" izz="0.0064720812182741125"/></inertial>
    <visual><origin xyz="-0.15159166580923808 0.0 -0.10071726196228864" rpy="0.0 0.9843656981248016 0.0"/><geometry><box size="0.1 0.1 0.364"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.15159166580923808 0.0 -0.10071726196228864" rpy="0.0 0.9843656981248016 0.0"/><geometry><box size="0.1 0.1 0.364"/></geometry></collision>
  </link>
  <link name="foot_r">
    <inertial><origin xyz="0.0002617946029061513 -0.0030000000000000027 -0.024998629234137815" rpy="0.0 -0.010471975511965992 0.0"/><mass value="3.3756345177664975"/><inertia ixx="0.030966945854483938" ixy="0" ixz="0" iyy="0.05971047377326567" iyz="0" izz="0.08927090524534688"/></inertial>
    <visual><origin xyz="0.0002617946029061513 -0.0030000000000000027 -0.024998629234137815" rpy="0.0 -0.010471975511965992 0.0"/><geometry><box size="0.4580000000000001 0.32800000000000007 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.0002617946029061513 -0.0030000000000000027 -0.024998629234137815" rpy="0.0 -0.010471975511965992 0.0"/><geometry><box size="0.4580000000000001 0.32800000000000007 0.05"/></geometry></collision>
  </link>
  <joint name="upper_hip" type="revolute">
    <parent link="hip"/><child link="lower_torso"/><origin xyz="0.0 0.0 0.04999999999999999" rpy="0 0 0"/>
    <axis xyz="-0.04969039949999538 -0.09938079899999076 -0.9938079899999066"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="torso" type="revolute">
    <parent link="lower_torso"/><child link="upper_torso"/><origin xyz="0.26557320502303133 0.0 0.3279555957348418" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_l" type="revolute">
    <parent link="hip"/><child link="thigh_l"/><origin xyz="0.0 0.1 0.0" rpy="0 0 0"/>
    <axis xyz="-0.026647986724426396 0.737260966042463 -0.6750823303521348"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/><child link="shin_l"/><origin xyz="-0.019125151954514977 0.0 -0.10629312566067817" rpy="0 0 0"/>
    <axis xyz="-0.5961158508618314 -0.08515940726597586 0.7983694431185241"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="shin_l"/><child link="foot_l"/><origin xyz="-0.30318333161847616 0.0 -0.20143452392457728" rpy="0 0 0"/>
    <axis xyz="0.3596915212103588 0.24901720699178678 -0.899228803025897"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_r" type="revolute">
    <parent link="hip"/><child link="thigh_r"/><origin xyz="0.0 -0.1 0.0" rpy="0 0 0"/>
    <axis xyz="0.026647986724426396 0.737260966042463 0.6750823303521348"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/><child link="shin_r"/><origin xyz="-0.019125151954514977 0.0 -0.10629312566067817" rpy="0 0 0"/>
    <axis xyz="0.5961158508618314 -0.08515940726597586 -0.7983694431185241"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shin_r"/><child link="foot_r"/><origin xyz="-0.30318333161847616 0.0 -0.20143452392457728" rpy="0 0 0"/>
    <axis xyz="-0.3596915212103588 0.24901720699178678 0.899228803025897"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
</robot>
