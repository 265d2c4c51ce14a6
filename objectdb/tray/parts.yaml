# Construction ground truth: which part each face of mesh.obj came from and the area
# label that part should have. Used to measure the clustering, never as the labels.
parts:
- name: base
  truth: F
  faces:
  - 0
  - 12
- name: rim_front
  truth: F
  faces:
  - 12
  - 24
- name: rim_back
  truth: F
  faces:
  - 24
  - 36
- name: rim_left
  truth: F
  faces:
  - 36
  - 48
- name: rim_right
  truth: F
  faces:
  - 48
  - 60
