# Pioneer 3-DX "blue", hand-tuned for the lab -- do not overwrite
; copied from /usr/local/Aria/params and edited
ConfigVersion 2.0
RobotRadius 260

Section General settings
Class Pioneer
Subclass p3dx
RobotRadius 265		; measured with the bumper ring on
RobotWidth	430   
RobotLength 520.00000
MaxVelocity 1500 

Section Conversion factors
DistConvFactor 0.4850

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

Section Laser parameters
LaserPossessed true
LaserAutoConnect true
LaserType urg2.0
LaserPortType serial
LaserPort /dev/ttyACM0
LaserX 160
LaserStartDegrees -120
LaserEndDegrees 120
LaserIncrement 360/1024
