# Construction ground truth: which part each face of mesh.obj came from and the area
# label that part should have. Used to measure the clustering, never as the labels.
parts:
- name: loaf
  truth: F
  faces:
  - 0
  - 12
- name: crust
  truth: F
  faces:
  - 12
  - 76
