<?xml version="1.0"?>
<!-- Written by bench/peers/urdf/make_chains.py (seed 7); do not edit. -->
<robot name="arm7">
  <link name="base">
    <inertial>
      <origin xyz="0.0326852125 -0.0376198039 0.0334858447" rpy="0 0 0"/>
      <mass value="2.64766553"/>
      <inertia ixx="0.0266348834" ixy="-0.00224605322" ixz="0.00100390614" iyy="0.00854377377" iyz="-0.00504712044" izz="0.0273443423"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0.0716334308 0.0123364718 0.149170119" rpy="0.666757148 -0.634784247 0.501855843"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.0138913469 -0.0127602457 0.0821616699" rpy="-0.44039883 -0.294041287 0.180399973"/>
      <mass value="1.010906"/>
      <inertia ixx="0.00602002775" ixy="-0.00147947187" ixz="-0.000489369793" iyy="0.00573671723" iyz="0.000784007682" izz="0.0046902151"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="-0.0115852311 -0.0297364527 0.196390466" rpy="-0.0655418731 -0.280326204 0.412131274"/>
    <axis xyz="-0.8 0 0.6"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.0480174847 -0.0381934222 0.0627184233" rpy="0 0 0"/>
      <mass value="2.15718441"/>
      <inertia ixx="0.0249545593" ixy="0.002422719" ixz="0.000458233634" iyy="0.0177523927" iyz="-0.00533512274" izz="0.0224117604"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="-0.0556824745 -0.00176590392 0.0598018143" rpy="0.235502199 0.370399213 0.102236316"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.0444681095 -0.00259016626 0.0996228308" rpy="0.201492021 0.147128855 0.493095939"/>
      <mass value="2.65133787"/>
      <inertia ixx="0.0323181254" ixy="0.00775061219" ixz="-0.000895363851" iyy="0.0254873688" iyz="-0.00236045918" izz="0.0346239344"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0515079659 -0.0344647149 0.146447861" rpy="0.236113802 -0.668411901 -0.0536265992"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.00494399091 0.0383383826 0.122891976" rpy="0 0 0"/>
      <mass value="0.670535461"/>
      <inertia ixx="0.00414733525" ixy="-0.000371123128" ixz="-0.00082184485" iyy="0.00559764231" iyz="0.000758349963" izz="0.00354656789"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="-0.0354526297 -0.0135525572 0.139692791" rpy="0.537869958 0.640823686 -0.488710732"/>
    <axis xyz="0 0.6 -0.8"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="-0.00810534989 -0.0130746427 0.0849511836" rpy="0 0 0"/>
      <mass value="0.69340964"/>
      <inertia ixx="0.00490325849" ixy="0.000754767149" ixz="0.00100057915" iyy="0.00522429875" iyz="0.0012165466" izz="0.00589339669"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.0304789851 0.00247862929 0.204398187" rpy="0.246680115 -0.624409949 0.559346214"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="-0.0437752178 -0.0432652384 0.0313144778" rpy="-0.159946348 -0.447424396 -0.499766718"/>
      <mass value="2.38391457"/>
      <inertia ixx="0.0260553308" ixy="-0.000914498963" ixz="0.0081805088" iyy="0.0394638338" iyz="0.00194038582" izz="0.0373843528"/>
    </inertial>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="-0.0557976108 -0.0637657011 0.140902481" rpy="-0.664298759 0.524065328 0.159696583"/>
    <axis xyz="0.48 0.6 0.64"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="-0.00340105408 -0.00161653436 0.0128826992" rpy="-0.157364162 -0.235243108 0.328855378"/>
      <mass value="0.615941359"/>
      <inertia ixx="0.00465850586" ixy="-4.67103404e-05" ixz="-0.000568767772" iyy="0.00517885605" iyz="8.69405509e-05" izz="0.00454400241"/>
    </inertial>
  </link>
</robot>
