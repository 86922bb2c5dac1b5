observation: pixels
frame_stack: 3
action_repeat: 2
render_quality: fast
