hotrack_add_module_tests(core LINK hotrack)
