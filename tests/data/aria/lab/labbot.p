# labbot: our own base, built on a P3-DX controller
Section General settings
Class Pioneer
Subclass labbot
RobotRadius 300
RobotWidth 500
RobotLength 600

Section Sonar parameters
SonarNum 16
SonarUnit 0 69 136 90
SonarUnit 1 114 119 50
SonarUnit 2 148 78 30
SonarUnit 3 166 27 10
SonarUnit 4 166 -27 -10
SonarUnit 5 148 -78 -30
SonarUnit 6 114 -119 -50
SonarUnit 7 69 -136 -90
