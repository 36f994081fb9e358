cmake_minimum_required(VERSION 3.22)
project(lfg4d VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
# Shared libraries refuse undefined symbols, so a back-edge (recon using render, say) fails to link.
set(CMAKE_SHARED_LINKER_FLAGS "${CMAKE_SHARED_LINKER_FLAGS} -Wl,--no-undefined")
set(BUILD_SHARED_LIBS ON)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# AddressSanitizer + UndefinedBehaviorSanitizer for the whole project, in a build folder of its own
# (docs/sanitizers-and-fuzzing.md). Any report fails the run: UBSan does not recover.
option(LFG_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# libFuzzer targets in tests/fuzz (needs clang: -DCMAKE_CXX_COMPILER=clang++); implies the sanitizers.
option(LFG_FUZZ "Build the libFuzzer targets of tests/fuzz" OFF)
if(LFG_SANITIZE OR LFG_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LFG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LFG_FUZZ needs clang (apt-get install clang; cmake -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for libFuzzer in every library it reaches
endif()

# Every dependency is a Debian package; a missing one names the package to install.
function(lfg_require found debian_package what)
  if(NOT ${found})
    message(FATAL_ERROR "${what} not found: install the Debian package '${debian_package}' (./setup.sh installs everything)")
  endif()
endfunction()

find_package(PkgConfig QUIET)
lfg_require(PkgConfig_FOUND pkg-config "pkg-config")
find_package(Eigen3 3.4 QUIET NO_MODULE)
lfg_require(Eigen3_FOUND libeigen3-dev "Eigen3")
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs videoio video calib3d)
lfg_require(OpenCV_FOUND libopencv-dev "OpenCV")
find_package(nlohmann_json QUIET)
lfg_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann-json")
find_package(CLI11 QUIET)
lfg_require(CLI11_FOUND libcli11-dev "CLI11")
find_package(spdlog QUIET)
lfg_require(spdlog_FOUND libspdlog-dev "spdlog")
find_package(ZLIB QUIET)
lfg_require(ZLIB_FOUND zlib1g-dev "zlib")
find_package(PNG QUIET)  # recon/library_logs.cpp quiets the libpng OpenCV decodes with
lfg_require(PNG_FOUND libpng-dev "libpng")
find_package(nanoflann QUIET)
lfg_require(nanoflann_FOUND libnanoflann-dev "nanoflann")
find_package(Ceres QUIET)
lfg_require(Ceres_FOUND libceres-dev "Ceres Solver")
# glog (Ceres's and c10d's logger): lfg_core quiets it (recon/library_logs.cpp).
find_package(glog QUIET)
lfg_require(glog_FOUND libgoogle-glog-dev "glog")
# Debian's Ceres (and the BLAS::BLAS its FindSuiteSparse finds) link ATLAS's libf77blas and libatlas, a
# generic, untuned build. In the process, ATLAS's sgemm_ then comes before libblas.so.3's, and LibTorch's
# every float matmul ran on it: 40 GFLOP/s where OpenBLAS gives 110 on one core (docs/performance.md). Both
# targets take the BLAS the system chose at run time instead (libblas.so.3; set-up installs OpenBLAS,
# which LibTorch links too); runtime_info's sgemm_library() says which one the process calls.
find_library(LFG_SYSTEM_BLAS NAMES libblas.so.3)
if(NOT LFG_SYSTEM_BLAS)
  message(WARNING "no libblas.so.3: Ceres's BLAS link is left as it is (install libopenblas0-pthread)")
endif()
foreach(target Ceres::ceres BLAS::BLAS)
  if(LFG_SYSTEM_BLAS AND TARGET ${target})
    get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
    list(FILTER links EXCLUDE REGEX "/lib(blas|f77blas|atlas)\\.so$")
    set_target_properties(${target} PROPERTIES INTERFACE_LINK_LIBRARIES "${LFG_SYSTEM_BLAS};${links}")
  endif()
endforeach()
# LibTorch: Debian's CPU build (libtorch-dev) by default. LFG_TORCH=official takes another one, found
# only through Torch_DIR or CMAKE_PREFIX_PATH: a libtorch download or the one inside a PyTorch wheel,
# CUDA included (docs/gpus-and-distributed.md, "Building against another LibTorch"; tools/gpu-check.sh does it on a GPU machine).
set(LFG_TORCH "debian" CACHE STRING "LibTorch to build against: debian (libtorch-dev) or official (Torch_DIR / CMAKE_PREFIX_PATH)")
set_property(CACHE LFG_TORCH PROPERTY STRINGS debian official)
if(LFG_TORCH STREQUAL "debian")
  find_package(Torch QUIET PATHS /usr/share/cmake/Torch /usr/lib/x86_64-linux-gnu/cmake/Torch)
  lfg_require(Torch_FOUND libtorch-dev "LibTorch")
elseif(LFG_TORCH STREQUAL "official")
  find_package(Torch QUIET NO_CMAKE_SYSTEM_PATH NO_SYSTEM_ENVIRONMENT_PATH)
  if(NOT Torch_FOUND)
    message(FATAL_ERROR "LFG_TORCH=official: no LibTorch found; pass -DTorch_DIR=LIBTORCH/share/cmake/Torch or "
                        "-DCMAKE_PREFIX_PATH=\"$(python3 -c 'import torch; print(torch.utils.cmake_prefix_path)')\"")
  endif()
  # Debian's OpenCV, spdlog, Ceres... use the C++11 string ABI; a LibTorch built with the old one
  # cannot link with them (undefined std::string symbols).
  if(TORCH_CXX_FLAGS MATCHES "_GLIBCXX_USE_CXX11_ABI=0")
    message(FATAL_ERROR "${Torch_DIR}: this LibTorch uses the pre-C++11 string ABI (_GLIBCXX_USE_CXX11_ABI=0); "
                        "take a cxx11-ABI build (PyTorch wheels from 2.6 on, or libtorch-cxx11-abi-*)")
  endif()
else()
  message(FATAL_ERROR "LFG_TORCH must be debian or official, not '${LFG_TORCH}'")
endif()
# A CUDA LibTorch registers its GPU backend from libtorch_cuda's static initialisers; nothing of ours
# calls into it, so a linker that drops unreferenced libraries (--as-needed) would leave
# torch::cuda::is_available() false.
set(LFG_TORCH_CUDA OFF)
if(TARGET torch_cuda)
  set(LFG_TORCH_CUDA ON)
  add_link_options(LINKER:--no-as-needed)
endif()
message(STATUS "LibTorch ${Torch_VERSION} (${LFG_TORCH}) from ${Torch_DIR}, CUDA: ${LFG_TORCH_CUDA}")
# c10d's backends for distributed training (recon/train/distributed.cpp): Gloo's headers (Debian:
# libgloo-dev; an official LibTorch ships none, tools/gpu-check.sh carries Debian's: c10d's headers
# take only type names from them, all Gloo code runs inside LibTorch), NCCL's where the LibTorch has CUDA.
find_path(GLOO_INCLUDE_DIR gloo/config.h HINTS ${TORCH_INCLUDE_DIRS})
if(LFG_TORCH STREQUAL "debian")
  lfg_require(GLOO_INCLUDE_DIR libgloo-dev "Gloo")
endif()
if(LFG_TORCH_CUDA)
  find_path(NCCL_INCLUDE_DIR nccl.h HINTS ${TORCH_INCLUDE_DIRS} ENV NCCL_INCLUDE_DIR)
endif()
message(STATUS "c10d backends: Gloo ${GLOO_INCLUDE_DIR}, NCCL ${NCCL_INCLUDE_DIR}")
find_package(assimp QUIET)
lfg_require(assimp_FOUND libassimp-dev "assimp")
find_package(glfw3 QUIET)
lfg_require(glfw3_FOUND libglfw3-dev "GLFW")
pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
lfg_require(IMGUI_FOUND libimgui-dev "Dear ImGui")
# Lossless WebP for the SOG splat files' images (splat/webp_image.h).
pkg_check_modules(WEBP QUIET IMPORTED_TARGET libwebp)
lfg_require(WEBP_FOUND libwebp-dev "libwebp")
pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
lfg_require(OSMESA_FOUND libosmesa6-dev "OSMesa")
pkg_check_modules(EGL QUIET IMPORTED_TARGET egl)
lfg_require(EGL_FOUND libegl-dev "EGL")
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb)
lfg_require(STB_INCLUDE_DIR libstb-dev "stb")
find_library(STB_LIBRARY stb)
lfg_require(STB_LIBRARY libstb-dev "stb")
find_package(GTest QUIET)
lfg_require(GTest_FOUND libgtest-dev "GoogleTest")
find_package(benchmark QUIET)
lfg_require(benchmark_FOUND libbenchmark-dev "Google Benchmark")

# Where tests and the default job look for the read-only material handed to the project.
set(LFG_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "shared/ folder beside the checkout")

# Each folder is one library; sources are globbed so a new file needs no CMake edit.
function(lfg_library name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(${name} ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
endfunction()

add_subdirectory(recon)
add_subdirectory(recon/model)
add_subdirectory(recon/train)
add_subdirectory(splat)
add_subdirectory(pipeline)
add_subdirectory(render)
add_subdirectory(ui)
add_subdirectory(app)

enable_testing()
add_subdirectory(tests)
if(LFG_FUZZ OR LFG_SANITIZE)
  add_subdirectory(tests/fuzz)  # the fuzz targets, and the sanitized reader tests (test_parsers)
endif()
