name: x
  retractor:
 stroke: 3
