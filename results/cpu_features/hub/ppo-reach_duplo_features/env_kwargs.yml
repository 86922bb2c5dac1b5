observation: features
frame_stack: 1
action_repeat: 2
render_quality: default
