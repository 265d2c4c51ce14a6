# Construction ground truth: which part each face of mesh.obj came from and the area
# label that part should have. Used to measure the clustering, never as the labels.
parts:
- name: bottom
  truth: F
  faces:
  - 0
  - 128
- name: wall
  truth: F
  faces:
  - 128
  - 384
- name: rim
  truth: E
  faces:
  - 384
  - 640
