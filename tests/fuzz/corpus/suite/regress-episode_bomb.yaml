format: socnav/suite@1
name: bomb
scenarios: [../canonical]
seeds: 1000000
policies: [a, b, c, d, e, f]
vary: {robot.max_speed: [0.5, 0.6, 0.7, 0.8]}
