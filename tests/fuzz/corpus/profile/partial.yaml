axes:
  x: {drivetrain: {gear_ratio: 3}}
