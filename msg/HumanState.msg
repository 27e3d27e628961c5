# The simulated (or tracked) person: where they are, how they move and how their body is posed.
Header header                        # frame_id: world
geometry_msgs/Pose root              # frame `human` in world: on the ground under the pelvis, x = facing
geometry_msgs/Vector3 velocity       # velocity of the root in world (m/s)
float64 heading                      # yaw of the facing direction in world (rad, counter-clockwise from x)
float64 yaw_rate                     # rad/s
geometry_msgs/Point[] keypoints      # 3-D keypoints in world, Keypoints2D order (COCO-17 + neck)
string activity                      # what the person does: "stand", "walk", "wave", "crouch", ...

# What a renderer needs to draw the same body (src/active_hpe body library).
uint32 body_shape                    # index of the body shape in the body library
uint32 appearance_seed               # seed of skin, hair and clothing colours
string[] bone_names                  # posed bones of the rig
float32[] bone_rotations             # per bone, a unit quaternion (x, y, z, w) of its local rotation
