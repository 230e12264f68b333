# A robot-type file with nothing odd in its geometry.
kind: robot-type
General settings:
  Class: Pioneer
  Subclass: good-type
  RobotRadius: 250.0
  RobotWidth: 400.0
  RobotLength: 500.0
  RobotLengthFront: 250.0
  RobotLengthRear: 250.0
Sonar parameters:
  SonarNum: 2
  SonarUnit:
    - {index: 0, x: 200, "y": 100, th: 30}
    - {index: 1, x: 200, "y": -100, th: -30}
Laser parameters:
  LaserAutoConnect: true
  LaserType: lms2xx
  LaserX: 300
  LaserY: 0
  LaserTh: 0.0
