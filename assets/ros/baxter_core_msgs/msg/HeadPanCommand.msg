float32 target       # radians
float32 speed_ratio  # fraction of the maximum speed, 0..1
float32 MAX_SPEED_RATIO = 1.0
float32 MIN_SPEED_RATIO = 0.0
uint8 enable_pan_request  # 0 disable pan, 1 enable pan, 2 leave as is
uint8 REQUEST_PAN_DISABLE = 0
uint8 REQUEST_PAN_ENABLE = 1
uint8 REQUEST_PAN_VOID = 2
