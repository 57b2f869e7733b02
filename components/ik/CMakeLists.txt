# Whole-body IK with TSRs and static stability (Sec. 4), solved with Ipopt.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(afford_ik STATIC src/ik.cpp)
target_include_directories(afford_ik PUBLIC include)
target_link_libraries(afford_ik PUBLIC afford_affordances afford_robot PRIVATE PkgConfig::IPOPT fmt::fmt)
afford_target_warnings(afford_ik)
target_compile_options(afford_ik PRIVATE -Wno-unused-parameter)  # Ipopt's headers
