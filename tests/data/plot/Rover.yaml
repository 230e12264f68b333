# A robot-name file over good-type.yaml: moves sonar 1 so that it faces inward and the laser inside.
kind: robot-name
name: Rover
Sonar parameters:
  SonarUnit:
    - {index: 1, x: 100, "y": -100, th: 150}
Laser parameters:
  LaserX: 100
