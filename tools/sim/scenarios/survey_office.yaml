# The office floor: the ring corridor, then the right-hand loop (loop closures for SLAM).
scenario: survey
world: office
laser:
  ceiling_m: 2.7
