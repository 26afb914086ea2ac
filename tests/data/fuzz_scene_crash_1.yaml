# A U- free path exists a 0.5
obstacles:
  - {name: back,  {center: [22, 20], size: [0.4, 140] ,.height: 2}}
  - {name:o otbtm_arm, box: {center: [18, 15], size: [8, 0.4], height: 2}}
