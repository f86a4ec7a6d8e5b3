# Warnings, sanitizers and clang-tidy, applied through one interface target so that
# consumers of the installed package never inherit them.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_library(hotrack_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(hotrack_warnings INTERFACE -Wall -Wextra -Wpedantic)
endif()

if(HOTRACK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HOTRACK_SANITIZE_THREAD)
  if(HOTRACK_SANITIZE)
    message(FATAL_ERROR "HOTRACK_SANITIZE_THREAD and HOTRACK_SANITIZE: ThreadSanitizer cannot be "
                        "combined with AddressSanitizer; configure two build trees")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(HOTRACK_CLANG_TIDY)
  find_program(HOTRACK_CLANG_TIDY_EXE NAMES clang-tidy clang-tidy-14)
  if(HOTRACK_CLANG_TIDY_EXE)
    set(HOTRACK_CLANG_TIDY_COMMAND "${HOTRACK_CLANG_TIDY_EXE}")
  endif()
endif()
