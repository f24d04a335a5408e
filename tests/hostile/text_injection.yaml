# Hostile text in every free-text field a config has: spreadsheet formulas, HTML and a remote
# image in Markdown, terminal escapes (CSI colour, OSC 8 link), a bare CR, a line break, and
# matplotlib mathtext that does not parse. `validate` accepts all of it (they are labels), so
# every writer must show it literally (tests/test_hostile_text.py).
name: hostile_text
description: "=HYPERLINK(\"http://127.0.0.1:9/x\",\"click\") <script>alert(1)</script> ![img](http://127.0.0.1:9/track.png) \e[31mred\e[0m \e]8;;http://127.0.0.1:9/\e\\link\e]8;;\e\\ # heading"

network:
  inertias:
    - {name: motor, inertia: 0.12 kg*m^2, label: "+cmd|' /C calc'!A0"}
    - {name: pinion, inertia: 1.5e-3 kg*m^2, label: "<img src=x onerror=alert(1)>"}
    - {name: wheel, inertia: 2.0e-2 kg*m^2, label: "line one\nline two | pipe"}
    - {name: absorber, inertia: 0.40 kg*m^2, label: "bare\rCR and \e[2J clear"}
  couplings:
    - type: shaft
      name: "=1+1"
      between: [motor, pinion]
      stiffness: 15 kN*m/rad
      damping: 2 N*m*s/rad
      group: "$\\sqrt[$"
    - type: mesh
      name: "@SUM(A1:A9)"
      between: [pinion, wheel]
      radii: [25 mm, 75 mm]
      stiffness: 4.0e8 N/m
      group: "-2+3 \e]8;;http://127.0.0.1:9/\e\\osc\e]8;;\e\\"
    - type: shaft
      name: "output\tshaft"
      between: [wheel, absorber]
      stiffness: 40 kN*m/rad
      group: "**bold** `code` [link](http://127.0.0.1:9/) \r\n- list"
  roles:
    engine: motor
    gearbox: pinion
    output: wheel

damping:
  modal: 0.02

engine:
  cylinders: 4
  strokes: 4
  idle_rpm: 750
  max_rpm: 6500

frf:
  excite: motor
  responses: [motor, pinion, wheel, absorber]
  fmin: 1
  fmax: 2000
  points: 200
  log: true

checks:
  - type: mode-frequency
    mode: "$\\sqrt[$"
    above: 1 Hz
  - type: mode-frequency
    name: "clearance \e[31m\x01\x0c\x7f check"
    mode: "-2+3 \e]8;;http://127.0.0.1:9/\e\\osc\e]8;;\e\\"
    below: 100 kHz
