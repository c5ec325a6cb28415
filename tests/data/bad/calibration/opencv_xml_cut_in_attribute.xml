<?xml version="1.0"?>
<opencv_storage>
<cameras>
  <_>
    <camera_name>cam1</camera_name>
    <camera_matrix type_id=