<!-- an SDFormat file -->
<sdf version="1.7">
  <model name="m">
    <link name="base"/>
  </model>
</sdf>
