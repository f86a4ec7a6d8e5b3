hotrack_add_module_tests(eval LINK hotrack)
