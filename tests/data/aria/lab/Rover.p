; robot "Rover" -- per-robot overrides
; last changed by the summer students
Section General settings
RobotRadius 270 
; the width includes the laser mount,
  which sticks out on both sides
RobotWidth 440

Section GPS parameters
GPSPossessed false
GPSType	novatel

Section Laser parameters
LaserAutoConnect true
LaserType lms1xx
LaserPortType tcp
LaserPort 192.168.0.1:8102  
LaserX 55

Section Sonar parameters
SonarNum 16
SonarUnit 0 70 136 90
SonarUnit 7 70 -136 -90
