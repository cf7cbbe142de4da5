solid cube
  facet normal 0 0 1
  endfacet
endsolid cube
