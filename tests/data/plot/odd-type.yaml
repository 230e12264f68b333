# A robot-type file with one of each geometric oddity p2cfg params plot --check reports.
kind: robot-type
General settings:
  Class: Pioneer
  Subclass: odd-type
  RobotRadius: 250.0
  RobotWidth: 400.0
  RobotLength: 500.0
  RobotLengthFront: 200.0
  RobotLengthRear: 300.0
Sonar parameters:
  SonarNum: 5
  SonarUnit:
    - {index: 0, x: 150, "y": 100, th: 90}
    - {index: 1, x: 150, "y": -100, th: 90}
    - {index: 2, x: 190, "y": 0, th: 0}
    - {index: 3, x: 190, "y": 0, th: 360}
Laser parameters:
  LaserAutoConnect: true
  LaserType: lms1XX
  LaserX: 400
  LaserY: 0
  LaserTh: 0.0
