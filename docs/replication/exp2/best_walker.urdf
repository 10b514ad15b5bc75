<?xml version="1.0"?>
<robot name="replicate_exp2_seed24">
  <link name="hip">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><mass value="1.4373088685015287"/><inertia ixx="0.005689347604485219" ixy="0" ixz="0" iyy="0.005689347604485219" iyz="0" izz="0.0017966360856269108"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry><material name="other"><color rgba="0.7 0.7 0.7 1"/></material></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="lower_torso">
    <inertial><origin xyz="-0.05502721327619863 0.0 0.13090456752556712" rpy="0.0 -0.39793506945470714 0.0"/><mass value="0.38226299694189597"/><inertia ixx="0.0028878695208970438" ixy="0" ixz="0" iyy="0.0028878695208970438" iyz="0" izz="0.0006371049949031601"/></inertial>
    <visual><origin xyz="-0.05502721327619863 0.0 0.13090456752556712" rpy="0.0 -0.39793506945470714 0.0"/><geometry><box size="0.1 0.1 0.28400000000000003"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="-0.05502721327619863 0.0 0.13090456752556712" rpy="0.0 -0.39793506945470714 0.0"/><geometry><box size="0.1 0.1 0.28400000000000003"/></geometry></collision>
  </link>
  <link name="upper_torso">
    <inertial><origin xyz="0.002826968317031553 0.0 0.08995559043291579" rpy="0.0 0.031415926535897976 0.0"/><mass value="0.38226299694189597"/><inertia ixx="0.0013506625891946992" ixy="0" ixz="0" iyy="0.0013506625891946992" iyz="0" izz="0.0006371049949031601"/></inertial>
    <visual><origin xyz="0.002826968317031553 0.0 0.08995559043291579" rpy="0.0 0.031415926535897976 0.0"/><geometry><box size="0.1 0.1 0.18000000000000002"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="0.002826968317031553 0.0 0.08995559043291579" rpy="0.0 0.031415926535897976 0.0"/><geometry><box size="0.1 0.1 0.18000000000000002"/></geometry></collision>
  </link>
  <link name="thigh_l">
    <inertial><origin xyz="-0.18113064576612906 0.0 -0.12309625974961658" rpy="0.0 0.9738937226128359 0.0"/><mass value="2.5688073394495414"/><inertia ixx="0.043208195718654446" ixy="0" ixz="0" iyy="0.043208195718654446" iyz="0" izz="0.004281345565749236"/></inertial>
    <visual><origin xyz="-0.18113064576612906 0.0 -0.12309625974961658" rpy="0.0 0.9738937226128359 0.0"/><geometry><box size="0.1 0.1 0.43800000000000006"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.18113064576612906 0.0 -0.12309625974961658" rpy="0.0 0.9738937226128359 0.0"/><geometry><box size="0.1 0.1 0.43800000000000006"/></geometry></collision>
  </link>
  <link name="shin_l">
    <inertial><origin xyz="0.05368009528755957 0.0 -0.1443414263817513" rpy="0.0 -0.3560471674068433 0.0"/><mass value="1.4678899082568804"/><inertia ixx="0.012827400611620797" ixy="0" ixz="0" iyy="0.012827400611620797" iyz="0" izz="0.0024464831804281344"/></inertial>
    <visual><origin xyz="0.05368009528755957 0.0 -0.1443414263817513" rpy="0.0 -0.3560471674068433 0.0"/><geometry><box size="0.1 0.1 0.30800000000000005"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.05368009528755957 0.0 -0.1443414263817513" rpy="0.0 -0.3560471674068433 0.0"/><geometry><box size="0.1 0.1 0.30800000000000005"/></geometry></collision>
  </link>
  <link name="foot_l">
    <inertial><origin xyz="0.005453581034913557 0.010999999999999996 -0.024397919048468664" rpy="0.0 -0.2199114857512855 0.0"/><mass value="4.862385321100916"/><inertia ixx="0.07317241590214067" ixy="0" ixz="0" iyy="0.0691269113149847" iyz="0" izz="0.14027333333333333"/></inertial>
    <visual><origin xyz="0.005453581034913557 0.010999999999999996 -0.024397919048468664" rpy="0.0 -0.2199114857512855 0.0"/><geometry><box size="0.41000000000000003 0.42200000000000004 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.005453581034913557 0.010999999999999996 -0.024397919048468664" rpy="0.0 -0.2199114857512855 0.0"/><geometry><box size="0.41000000000000003 0.42200000000000004 0.05"/></geometry></collision>
  </link>
  <link name="thigh_r">
    <inertial><origin xyz="-0.18113064576612906 0.0 -0.12309625974961658" rpy="0.0 0.9738937226128359 0.0"/><mass value="2.5688073394495414"/><inertia ixx="0.043208195718654446" ixy="0" ixz="0" iyy="0.043208195718654446" iyz="0" izz="0.004281345565749236"/></inertial>
    <visual><origin xyz="-0.18113064576612906 0.0 -0.12309625974961658" rpy="0.0 0.9738937226128359 0.0"/><geometry><box size="0.1 0.1 0.43800000000000006"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.18113064576612906 0.0 -0.12309625974961658" rpy="0.0 0.9738937226128359 0.0"/><geometry><box size="0.1 0.1 0.43800000000000006"/></geometry></collision>
  </link>
  <link name="shin_r">
    <inertial><origin xyz="0.05368009528755957 0.0 -0.1443414263817513" rpy="0.0 -0.3560471674068433 0.0"/><mass value="1.4678899082568804"/><inertia ixx="0.012827400611620797" ixy="0" ixz="0" iyy="0.012827400611620797" iyz="0" izz="0.0024464831804281344"/></inertial>
    <visual><origin xyz="0.05368009528755957 0.0 -0.1443414263817513" rpy="0.0 -0.3560471674068433 0.0"/><geometry><box size="0.1 0.1 0.30800000000000005"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="0.05368009528755957 0.0 -0.1443414263817513" rpy="0.0 -0.3560471674068433 0.0"/><geometry><box size="0.1 0.1 0.30800000000000005"/></geometry></collision>
  </link>
  <link name="foot_r">
    <inertial><origin xyz="0.005453581034913557 -0.010999999999999996 -0.024397919048468664" rpy="0.0 -0.2199114857512855 0.0"/><mass value="4.862385321100916"/><inertia ixx="0.07317241590214067" ixy="0" ixz="0" iyy="0.0691269113149847" iyz="0" izz="0.14027333333333333"/></inertial>
    <visual><origin xyz="0.005453581034913557 -0.010999999999999996 -0.024397919048468664" rpy="0.0 -0.2199114857512855 0.0"/><geometry><box size="0.41000000000000003 0.42200000000000004 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="0.005453581034913557 -0.010999999999999996 -0.024397919048468664" rpy="0.0 -0.2199114857512855 0.0"/><geometry><box size="0.41000000000000003 0.42200000000000004 0.05"/></geometry></collision>
  </link>
  <joint name="upper_hip" type="revolute">
    <parent link="hip"/><child link="lower_torso"/><origin xyz="0.0 0.0 0.050000000000000044" rpy="0 0 0"/>
    <axis xyz="-0.9941484454849092 0.10386625549842343 -0.029676072999549552"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="torso" type="revolute">
    <parent link="lower_torso"/><child link="upper_torso"/><origin xyz="-0.11005442655239726 0.0 0.2618091350511341" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_l" type="revolute">
    <parent link="hip"/><child link="thigh_l"/><origin xyz="0.0 0.1 0.0" rpy="0 0 0"/>
    <axis xyz="0.07805342389920733 -0.9756677987400908 -0.20489023773541903"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/><child link="shin_l"/><origin xyz="-0.3622612915322581 0.0 -0.24619251949923326" rpy="0 0 0"/>
    <axis xyz="0.6672020468179432 0.7287899280626765 -0.15396970311183308"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="shin_l"/><child link="foot_l"/><origin xyz="0.10736019057511909 0.0 -0.2886828527635026" rpy="0 0 0"/>
    <axis xyz="-0.8518609800990969 -0.29859044663267326 -0.43032152602944074"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_r" type="revolute">
    <parent link="hip"/><child link="thigh_r"/><origin xyz="0.0 -0.1 0.0" rpy="0 0 0"/>
    <axis xyz="-0.07805342389920733 -0.9756677987400908 0.20489023773541903"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/><child link="shin_r"/><origin xyz="-0.3622612915322581 0.0 -0.24619251949923326" rpy="0 0 0"/>
    <axis xyz="-0.6672020468179432 0.7287899280626765 0.15396970311183308"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shin_r"/><child link="foot_r"/><origin xyz="0.10736019057511909 0.0 -0.2886828527635026" rpy="0 0 0"/>
    <axis xyz="0.8518609800990969 -0.29859044663267326 0.43032152602944074"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
</robot>
