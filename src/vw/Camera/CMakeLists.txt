# Camera: camera models (pinhole with lens distortion, CAHV, CAHVOR(E), linescan), camera
# transforms and linearization, Bayer demosaicing, EXIF. Tests read real images through FileIO.
vw_add_module(Camera DEPENDS FileIO)
