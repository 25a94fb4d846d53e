<?xml version="1.0"?>
<robot name="two_link">
</robot>
