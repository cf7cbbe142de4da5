<!-- nothing inside -->
<robot name="quirk"/>
