vw_add_module(Core LIBRARIES Threads::Threads)
