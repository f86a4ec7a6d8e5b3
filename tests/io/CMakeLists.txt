hotrack_add_module_tests(io LINK hotrack INTERNAL png_header_test)
