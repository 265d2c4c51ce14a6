# Construction ground truth: which part each face of mesh.obj came from and the area
# label that part should have. Used to measure the clustering, never as the labels.
parts:
- name: board
  truth: F
  faces:
  - 0
  - 12
- name: panel_left
  truth: F
  faces:
  - 12
  - 24
- name: panel_right
  truth: F
  faces:
  - 24
  - 36
