kind: checklist
robot: Scout
