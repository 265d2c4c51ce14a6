# Construction ground truth: which part each face of mesh.obj came from and the area
# label that part should have. Used to measure the clustering, never as the labels.
parts:
- name: body
  truth: F
  faces:
  - 0
  - 160
- name: shoulder
  truth: F
  faces:
  - 160
  - 320
- name: neck
  truth: F
  faces:
  - 320
  - 416
- name: mouth
  truth: E
  faces:
  - 416
  - 512
