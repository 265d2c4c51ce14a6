# Construction ground truth: which part each face of mesh.obj came from and the area
# label that part should have. Used to measure the clustering, never as the labels.
parts:
- name: base
  truth: F
  faces:
  - 0
  - 192
- name: rim
  truth: F
  faces:
  - 192
  - 576
