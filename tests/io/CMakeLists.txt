hotrack_add_module_tests(io LINK hotrack)
