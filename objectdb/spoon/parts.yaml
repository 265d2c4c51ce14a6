# Construction ground truth: which part each face of mesh.obj came from and the area
# label that part should have. Used to measure the clustering, never as the labels.
parts:
- name: handle
  truth: F
  faces:
  - 0
  - 12
- name: bowl
  truth: E
  faces:
  - 12
  - 780
