# The default: two laps around the lab's table and pillar at hover rate (for SLAM).
scenario: survey
world: lab
