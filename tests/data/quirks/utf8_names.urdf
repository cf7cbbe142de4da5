<?xml version="1.0" encoding="UTF-8"?>
<!-- Gelenk für den Greifer: ü ß 関節 -->
<robot name="roboter">
  <link name="basis_ü"/>
  <link name="手"/>
  <joint name="gelenk_ß" type="fixed">
    <parent link="basis_ü"/>
    <child link="手"/>
  </joint>
</robot>
