<?xml version="1.0"?>
<!-- TEO humanoid, right arm, for cgda.
     Kinematics from TEO's public OpenRAVE model: every origin has zero rotation,
     the zero configuration is the arm hanging straight down. Lengths in metres,
     angles in radians (limits converted from degrees: see each joint's comment).
     The robot stands on a 0.3 m pedestal, as in the reference CGDA scenes; the
     trunk joints are held at 0 and appear as fixed joints. No meshes: cgda needs
     only the kinematics. The hand-held object ("hand" tool point) sits at
     (0, 0.00892, -0.2672) in the frame of FrontalRightWrist; cgda applies it as
     the default tool point of the embedded robot `teo`, and the fixed link "hand" carries it too. -->
<robot name="teo_right_arm">
  <link name="world"/>
  <link name="base"/>
  <link name="waist"/>
  <link name="right_shoulder_frontal_link"/>
  <link name="right_shoulder_sagittal_link"/>
  <link name="right_shoulder_axial_link"/>
  <link name="right_elbow_frontal_link"/>
  <link name="right_wrist_axial_link"/>
  <link name="right_wrist_frontal_link"/>
  <link name="hand"/>
  <joint name="pedestal" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
  </joint>
  <joint name="trunk" type="fixed">
    <parent link="base"/>
    <child link="waist"/>
    <origin xyz="0 0 0.1932" rpy="0 0 0"/>
  </joint>
  <!-- limits [-98.1, 106.0] deg, velocity 30 deg/s -->
  <joint name="FrontalRightShoulder" type="revolute">
    <parent link="waist"/>
    <child link="right_shoulder_frontal_link"/>
    <origin xyz="0 -0.26292 0.305" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7121679962064371" upper="1.8500490071139892" effort="100" velocity="0.5235987755982988"/>
  </joint>
  <!-- limits [-75.5, 22.4] deg, velocity 30 deg/s -->
  <joint name="SagittalRightShoulder" type="revolute">
    <parent link="right_shoulder_frontal_link"/>
    <child link="right_shoulder_sagittal_link"/>
    <origin xyz="0 -0.084 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.3177235852557188" upper="0.3909537524467298" effort="100" velocity="0.5235987755982988"/>
  </joint>
  <!-- limits [-80.1, 57.0] deg, velocity 30 deg/s -->
  <joint name="AxialRightShoulder" type="revolute">
    <parent link="right_shoulder_sagittal_link"/>
    <child link="right_shoulder_axial_link"/>
    <origin xyz="0 0 -0.329" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3980087308474578" upper="0.9948376736367679" effort="100" velocity="0.5235987755982988"/>
  </joint>
  <!-- limits [-99.6, 98.4] deg, velocity 30 deg/s -->
  <joint name="FrontalRightElbow" type="revolute">
    <parent link="right_shoulder_axial_link"/>
    <child link="right_elbow_frontal_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7383479349863522" upper="1.7174039839624204" effort="100" velocity="0.5235987755982988"/>
  </joint>
  <!-- limits [-80.4, 99.6] deg, velocity 30 deg/s -->
  <joint name="AxialRightWrist" type="revolute">
    <parent link="right_elbow_frontal_link"/>
    <child link="right_wrist_axial_link"/>
    <origin xyz="0 0 -0.202" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.4032447186034411" upper="1.7383479349863522" effort="100" velocity="0.5235987755982988"/>
  </joint>
  <!-- limits [-115.1, 44.7] deg, velocity 30 deg/s -->
  <joint name="FrontalRightWrist" type="revolute">
    <parent link="right_wrist_axial_link"/>
    <child link="right_wrist_frontal_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.008873969045473" upper="0.7801621756414654" effort="100" velocity="0.5235987755982988"/>
  </joint>
  <joint name="hand_object" type="fixed">
    <parent link="right_wrist_frontal_link"/>
    <child link="hand"/>
    <origin xyz="0 0.00892 -0.2672" rpy="0 0 0"/>
  </joint>
</robot>
