<!-- an include expanded in place -->
<robot name="outer">
  <link name="base"/>
  <robot name="inner">
    <link name="arm"/>
  </robot>
</robot>
