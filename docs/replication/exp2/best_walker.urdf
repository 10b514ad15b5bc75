<?xml version="1.0"?>
<robot name="replicate_exp2_seed19">
  <link name="hip">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><mass value="0.8000000000000002"/><inertia ixx="0.003166666666666668" ixy="0" ixz="0" iyy="0.003166666666666668" iyz="0" izz="0.0010000000000000002"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry><material name="other"><color rgba="0.7 0.7 0.7 1"/></material></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="lower_torso">
    <inertial><origin xyz="0.08716617594999297 0.0 0.17107325264416662" rpy="0.0 0.4712388980384689 0.0"/><mass value="0.7250000000000001"/><inertia ixx="0.00951296666666667" ixy="0" ixz="0" iyy="0.00951296666666667" iyz="0" izz="0.0012083333333333336"/></inertial>
    <visual><origin xyz="0.08716617594999297 0.0 0.17107325264416662" rpy="0.0 0.4712388980384689 0.0"/><geometry><box size="0.1 0.1 0.384"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="0.08716617594999297 0.0 0.17107325264416662" rpy="0.0 0.4712388980384689 0.0"/><geometry><box size="0.1 0.1 0.384"/></geometry></collision>
  </link>
  <link name="upper_torso">
    <inertial><origin xyz="-0.020924332952942187 0.0 0.07202202642577071" rpy="0.0 -0.28274333882308134 0.0"/><mass value="0.7250000000000001"/><inertia ixx="0.0019635416666666673" ixy="0" ixz="0" iyy="0.0019635416666666673" iyz="0" izz="0.0012083333333333336"/></inertial>
    <visual><origin xyz="-0.020924332952942187 0.0 0.07202202642577071" rpy="0.0 -0.28274333882308134 0.0"/><geometry><box size="0.1 0.1 0.15000000000000002"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="-0.020924332952942187 0.0 0.07202202642577071" rpy="0.0 -0.28274333882308134 0.0"/><geometry><box size="0.1 0.1 0.15000000000000002"/></geometry></collision>
  </link>
  <link name="thigh_l">
    <inertial><origin xyz="-0.07472727123220554 0.0 -0.10515148564898352" rpy="0.0 0.6178465552059924 0.0"/><mass value="1.5500000000000003"/><inertia ixx="0.009889516666666667" ixy="0" ixz="0" iyy="0.009889516666666667" iyz="0" izz="0.002583333333333334"/></inertial>
    <visual><origin xyz="-0.07472727123220554 0.0 -0.10515148564898352" rpy="0.0 0.6178465552059924 0.0"/><geometry><box size="0.1 0.1 0.258"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.07472727123220554 0.0 -0.10515148564898352" rpy="0.0 0.6178465552059924 0.0"/><geometry><box size="0.1 0.1 0.258"/></geometry></collision>
  </link>
  <link name="shin_l">
    <inertial><origin xyz="-0.048738041138160854 0.0 -0.12696693800361947" rpy="0.0 0.36651914291880927 0.0"/><mass value="2.4250000000000003"/><inertia ixx="0.01697176666666667" ixy="0" ixz="0" iyy="0.01697176666666667" iyz="0" izz="0.004041666666666668"/></inertial>
    <visual><origin xyz="-0.048738041138160854 0.0 -0.12696693800361947" rpy="0.0 0.36651914291880927 0.0"/><geometry><box size="0.1 0.1 0.272"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.048738041138160854 0.0 -0.12696693800361947" rpy="0.0 0.36651914291880927 0.0"/><geometry><box size="0.1 0.1 0.272"/></geometry></collision>
  </link>
  <link name="foot_l">
    <inertial><origin xyz="0.002613211581691338 0.07399999999999998 -0.024863047384206804" rpy="0.0 -0.1047197551196597 0.0"/><mass value="4.900000000000001"/><inertia ixx="0.10228913333333335" ixy="0" ixz="0" iyy="0.06440886666666669" iyz="0" izz="0.16465633333333338"/></inertial>
    <visual><origin xyz="0.002613211581691338 0.07399999999999998 -0.024863047384206804" rpy="0.0 -0.1047197551196597 0.0"/><geometry><box size="0.394 0.498 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.002613211581691338 0.07399999999999998 -0.024863047384206804" rpy="0.0 -0.1047197551196597 0.0"/><geometry><box size="0.394 0.498 0.05"/></geometry></collision>
  </link>
  <link name="thigh_r">
    <inertial><origin xyz="-0.07472727123220554 0.0 -0.10515148564898352" rpy="0.0 0.6178465552059924 0.0"/><mass value="1.5500000000000003"/><inertia ixx="0.009889516666666667" ixy="0" ixz="0" iyy="0.009889516666666667" iyz="0" izz="0.002583333333333334"/></inertial>
    <visual><origin xyz="-0.07472727123220554 0.0 -0.10515148564898352" rpy="0.0 0.6178465552059924 0.0"/><geometry><box size="0.1 0.1 0.258"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.07472727123220554 0.0 -0.10515148564898352" rpy="0.0 0.6178465552059924 0.0"/><geometry><box size="0.1 0.1 0.258"/></geometry></collision>
  </link>
  <link name="shin_r">
    <inertial><origin xyz="-0.048738041138160854 0.0 -0.12696693800361947" rpy="0.0 0.36651914291880927 0.0"/><mass value="2.4250000000000003"/><inertia ixx="0.01697176666666667" ixy="0" ixz="0" iyy="0.01697176666666667" iyz="0" izz="0.004041666666666668"/></inertial>
    <visual><origin xyz="-0.048738041138160854 0.0 -0.12696693800361947" rpy="0.0 0.36651914291880927 0.0"/><geometry><box size="0.1 0.1 0.272"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.048738041138160854 0.0 -0.12696693800361947" rpy="0.0 0.36651914291880927 0.0"/><geometry><box size="0.1 0.1 0.272"/></geometry></collision>
  </link>
  <link name="foot_r">
    <inertial><origin xyz="0.002613211581691338 -0.07399999999999998 -0.024863047384206804" rpy="0.0 -0.1047197551196597 0.0"/><mass value="4.900000000000001"/><inertia ixx="0.10228913333333335" ixy="0" ixz="0" iyy="0.06440886666666669" iyz="0" izz="0.16465633333333338"/></inertial>
    <visual><origin xyz="0.002613211581691338 -0.07399999999999998 -0.024863047384206804" rpy="0.0 -0.1047197551196597 0.0"/><geometry><box size="0.394 0.498 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.002613211581691338 -0.07399999999999998 -0.024863047384206804" rpy="0.0 -0.1047197551196597 0.0"/><geometry><box size="0.394 0.498 0.05"/></geometry></collision>
  </link>
  <joint name="upper_hip" type="revolute">
    <parent link="hip"/><child link="lower_torso"/><origin xyz="0.0 0.0 0.050000000000000044" rpy="0 0 0"/>
    <axis xyz="-0.01859841585440343 0.9485192085745741 0.31617306952485785"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="torso" type="revolute">
    <parent link="lower_torso"/><child link="upper_torso"/><origin xyz="0.17433235189998594 0.0 0.34214650528833324" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_l" type="revolute">
    <parent link="hip"/><child link="thigh_l"/><origin xyz="0.0 0.1 0.0" rpy="0 0 0"/>
    <axis xyz="0.7045998580503757 0.452205879047256 -0.546853621173426"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/><child link="shin_l"/><origin xyz="-0.1494545424644111 0.0 -0.21030297129796705" rpy="0 0 0"/>
    <axis xyz="-0.6124920747387834 -0.12249841494775662 0.7809273952919489"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="shin_l"/><child link="foot_l"/><origin xyz="-0.09747608227632171 0.0 -0.2539338760072389" rpy="0 0 0"/>
    <axis xyz="-0.5393278452989692 0.10575055790175876 0.8354294074238935"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_r" type="revolute">
    <parent link="hip"/><child link="thigh_r"/><origin xyz="0.0 -0.1 0.0" rpy="0 0 0"/>
    <axis xyz="-0.7045998580503757 0.452205879047256 0.546853621173426"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/><child link="shin_r"/><origin xyz="-0.1494545424644111 0.0 -0.21030297129796705" rpy="0 0 0"/>
    <axis xyz="0.6124920747387834 -0.12249841494775662 -0.7809273952919489"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shin_r"/><child link="foot_r"/><origin xyz="-0.09747608227632171 0.0 -0.2539338760072389" rpy="0 0 0"/>
    <axis xyz="0.5393278452989692 0.10575055790175876 -0.8354294074238935"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
</robot>
