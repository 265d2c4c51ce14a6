# Construction ground truth: which part each face of mesh.obj came from and the area
# label that part should have. Used to measure the clustering, never as the labels.
parts:
- name: housing
  truth: F
  faces:
  - 0
  - 128
- name: chuck
  truth: E
  faces:
  - 128
  - 224
- name: bit
  truth: E
  faces:
  - 224
  - 272
- name: grip
  truth: F
  faces:
  - 272
  - 284
- name: trigger
  truth: A
  faces:
  - 284
  - 296
- name: battery
  truth: F
  faces:
  - 296
  - 308
