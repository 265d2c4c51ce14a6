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
- name: head
  truth: F
  faces:
  - 416
  - 428
- name: nozzle
  truth: E
  faces:
  - 428
  - 492
- name: trigger
  truth: A
  faces:
  - 492
  - 504
