# expect: robot.configuration: unknown configuration name; did you mean 'wpilib'? (got wpilb; expected 1, 2, 3 or 4, or standard (= 2, the layout of ROS 2, WPILib and Modern Robotics; also ros2, wpilib, modern_robotics), or robot.roller_angles_deg)
robot: {configuration: wpilb}
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
