<?xml version="1.0"?>
<robot name="replicate_exp2_no_stuck_seed0">
  <link name="hip">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><mass value="2.193419740777667"/><inertia ixx="0.0086822864739116" ixy="0" ixz="0" iyy="0.0086822864739116" iyz="0" izz="0.0027417746759720845"/></inertial>
    <visual><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry><material name="other"><color rgba="0.7 0.7 0.7 1"/></material></visual>
    <collision><origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 -0.0 0.0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="lower_torso">
    <inertial><origin xyz="-0.05595493200807105 0.0 0.1413260258550142" rpy="0.0 -0.37699111843077515 0.0"/><mass value="0.3489531405782652"/><inertia ixx="0.0029781987371219685" ixy="0" ixz="0" iyy="0.0029781987371219685" iyz="0" izz="0.0005815885676304422"/></inertial>
    <visual><origin xyz="-0.05595493200807105 0.0 0.1413260258550142" rpy="0.0 -0.37699111843077515 0.0"/><geometry><box size="0.1 0.1 0.30400000000000005"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="-0.05595493200807105 0.0 0.1413260258550142" rpy="0.0 -0.37699111843077515 0.0"/><geometry><box size="0.1 0.1 0.30400000000000005"/></geometry></collision>
  </link>
  <link name="upper_torso">
    <inertial><origin xyz="0.12399353057918931 0.0 0.08617774872034922" rpy="0.0 0.9634217471008697 0.0"/><mass value="0.3489531405782652"/><inertia ixx="0.002942954469923563" ixy="0" ixz="0" iyy="0.002942954469923563" iyz="0" izz="0.0005815885676304422"/></inertial>
    <visual><origin xyz="0.12399353057918931 0.0 0.08617774872034922" rpy="0.0 0.9634217471008697 0.0"/><geometry><box size="0.1 0.1 0.30200000000000005"/></geometry><material name="torso"><color rgba="0.85 0.45 0.2 1"/></material></visual>
    <collision><origin xyz="0.12399353057918931 0.0 0.08617774872034922" rpy="0.0 0.9634217471008697 0.0"/><geometry><box size="0.1 0.1 0.30200000000000005"/></geometry></collision>
  </link>
  <link name="thigh_l">
    <inertial><origin xyz="-0.18024949518494315 0.0 -0.14286398946401146" rpy="0.0 0.9005898940290737 0.0"/><mass value="2.791625124626121"/><inertia ixx="0.051552010634762384" ixy="0" ixz="0" iyy="0.051552010634762384" iyz="0" izz="0.004652708541043536"/></inertial>
    <visual><origin xyz="-0.18024949518494315 0.0 -0.14286398946401146" rpy="0.0 0.9005898940290737 0.0"/><geometry><box size="0.1 0.1 0.4600000000000001"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.18024949518494315 0.0 -0.14286398946401146" rpy="0.0 0.9005898940290737 0.0"/><geometry><box size="0.1 0.1 0.4600000000000001"/></geometry></collision>
  </link>
  <link name="shin_l">
    <inertial><origin xyz="-0.04303710135019717 0.0 -0.025452070787518544" rpy="0.0 1.0367255756846319 0.0"/><mass value="2.2532402791625126"/><inertia ixx="0.003755400465270855" ixy="0" ixz="0" iyy="0.003755400465270855" iyz="0" izz="0.003755400465270855"/></inertial>
    <visual><origin xyz="-0.04303710135019717 0.0 -0.025452070787518544" rpy="0.0 1.0367255756846319 0.0"/><geometry><box size="0.1 0.1 0.1"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.04303710135019717 0.0 -0.025452070787518544" rpy="0.0 1.0367255756846319 0.0"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="foot_l">
    <inertial><origin xyz="-0.007725424859373664 0.1 -0.023776412907378863" rpy="0.0 0.3141592653589793 0.0"/><mass value="3.5094715852442673"/><inertia ixx="0.06867567962778334" ixy="0" ixz="0" iyy="0.07152420073113992" iyz="0" izz="0.13873760053173814"/></inertial>
    <visual><origin xyz="-0.007725424859373664 0.1 -0.023776412907378863" rpy="0.0 0.3141592653589793 0.0"/><geometry><box size="0.492 0.4820000000000001 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="-0.007725424859373664 0.1 -0.023776412907378863" rpy="0.0 0.3141592653589793 0.0"/><geometry><box size="0.492 0.4820000000000001 0.05"/></geometry></collision>
  </link>
  <link name="thigh_r">
    <inertial><origin xyz="-0.18024949518494315 0.0 -0.14286398946401146" rpy="0.0 0.9005898940290737 0.0"/><mass value="2.791625124626121"/><inertia ixx="0.051552010634762384" ixy="0" ixz="0" iyy="0.051552010634762384" iyz="0" izz="0.004652708541043536"/></inertial>
    <visual><origin xyz="-0.18024949518494315 0.0 -0.14286398946401146" rpy="0.0 0.9005898940290737 0.0"/><geometry><box size="0.1 0.1 0.4600000000000001"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.18024949518494315 0.0 -0.14286398946401146" rpy="0.0 0.9005898940290737 0.0"/><geometry><box size="0.1 0.1 0.4600000000000001"/></geometry></collision>
  </link>
  <link name="shin_r">
    <inertial><origin xyz="-0.04303710135019717 0.0 -0.025452070787518544" rpy="0.0 1.0367255756846319 0.0"/><mass value="2.2532402791625126"/><inertia ixx="0.003755400465270855" ixy="0" ixz="0" iyy="0.003755400465270855" iyz="0" izz="0.003755400465270855"/></inertial>
    <visual><origin xyz="-0.04303710135019717 0.0 -0.025452070787518544" rpy="0.0 1.0367255756846319 0.0"/><geometry><box size="0.1 0.1 0.1"/></geometry><material name="leg"><color rgba="0.3 0.5 0.8 1"/></material></visual>
    <collision><origin xyz="-0.04303710135019717 0.0 -0.025452070787518544" rpy="0.0 1.0367255756846319 0.0"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="foot_r">
    <inertial><origin xyz="-0.007725424859373664 -0.1 -0.023776412907378863" rpy="0.0 0.3141592653589793 0.0"/><mass value="3.5094715852442673"/><inertia ixx="0.06867567962778334" ixy="0" ixz="0" iyy="0.07152420073113992" iyz="0" izz="0.13873760053173814"/></inertial>
    <visual><origin xyz="-0.007725424859373664 -0.1 -0.023776412907378863" rpy="0.0 0.3141592653589793 0.0"/><geometry><box size="0.492 0.4820000000000001 0.05"/></geometry><material name="foot"><color rgba="0.25 0.25 0.25 1"/></material></visual>
    <collision><origin xyz="-0.007725424859373664 -0.1 -0.023776412907378863" rpy="0.0 0.3141592653589793 0.0"/><geometry><box size="0.492 0.4820000000000001 0.05"/></geometry></collision>
  </link>
  <joint name="upper_hip" type="revolute">
    <parent link="hip"/><child link="lower_torso"/><origin xyz="0.0 0.0 0.050000000000000044" rpy="0 0 0"/>
    <axis xyz="-0.22513997642853167 0.22513997642853167 0.9479577954885546"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="torso" type="revolute">
    <parent link="lower_torso"/><child link="upper_torso"/><origin xyz="-0.1119098640161421 0.0 0.2826520517100285" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_l" type="revolute">
    <parent link="hip"/><child link="thigh_l"/><origin xyz="0.0 0.1 0.0" rpy="0 0 0"/>
    <axis xyz="0.26624974105187643 0.7860706640579213 -0.5578566002991697"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/><child link="shin_l"/><origin xyz="-0.3604989903698863 0.0 -0.28572797892802293" rpy="0 0 0"/>
    <axis xyz="-0.42890472323909484 0.7316609984666913 -0.5298234816482936"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="shin_l"/><child link="foot_l"/><origin xyz="-0.08607420270039434 0.0 -0.05090414157503714" rpy="0 0 0"/>
    <axis xyz="-0.1106331505817755 0.7928709125027243 0.5992628989846173"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="lower_hip_r" type="revolute">
    <parent link="hip"/><child link="thigh_r"/><origin xyz="0.0 -0.1 0.0" rpy="0 0 0"/>
    <axis xyz="-0.26624974105187643 0.7860706640579213 0.5578566002991697"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/><child link="shin_r"/><origin xyz="-0.3604989903698863 0.0 -0.28572797892802293" rpy="0 0 0"/>
    <axis xyz="0.42890472323909484 0.7316609984666913 0.5298234816482936"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shin_r"/><child link="foot_r"/><origin xyz="-0.08607420270039434 0.0 -0.05090414157503714" rpy="0 0 0"/>
    <axis xyz="0.1106331505817755 0.7928709125027243 -0.5992628989846173"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="1000"/><dynamics damping="0" friction="0"/>
  </joint>
</robot>
