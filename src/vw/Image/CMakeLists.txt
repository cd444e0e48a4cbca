vw_add_module(Image DEPENDS Math)
