project('helisim', 'c',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>=1.1.0',
  default_options: ['c_std=c11', 'warning_level=3', 'buildtype=release', 'b_ndebug=if-release'])

py = import('python').find_installation(pure: false)
cc = meson.get_compiler('c')
m_dep = cc.find_library('m', required: false)
threads_dep = dependency('threads')

# LAPACKE: the pinned scipy-openblas32 wheel (default; its header prefixes
# every symbol with "scipy_"), or a system LAPACKE found by pkg-config.
if get_option('lapacke') == 'system'
  lapacke_dep = dependency('lapacke')
  lapacke_args = []
  rpath = ''
else
  ob = run_command(py, '-c',
    'import scipy_openblas32 as s; print(s.get_include_dir()); print(s.get_lib_dir()); print(s.get_library())',
    check: true).stdout().strip().split('\n')
  ob_inc = ob[0]
  ob_lib = ob[1]
  ob_name = ob[2]
  # -L/-l rather than the library's absolute path: meson would otherwise keep
  # the build environment's lib folder in the installed RUNPATH.
  lapacke_dep = declare_dependency(
    compile_args: ['-I' + ob_inc],
    link_args: ['-L' + ob_lib, '-l' + ob_name])
  lapacke_args = ['-DHS_SCIPY_OPENBLAS=1']
  # The library travels inside the package, next to helisim/_core*.so, found
  # through an $ORIGIN RUNPATH: scipy-openblas32 is a build requirement only.
  # (auditwheel repair moves it to helisim.libs/ and rewrites the RUNPATH.)
  install_data(ob_lib / 'lib' + ob_name + '.so',
    install_dir: py.get_install_dir() / 'helisim')
  # (An editable install loads the extension from the build folder, where
  # helisim/_openblas.py finds the library in the scipy-openblas32 build
  # requirement instead.)
  rpath = '$ORIGIN'
endif

inc = include_directories('csrc/include', 'csrc')

core_sources = files(
  'csrc/status.c',
  'csrc/params.c',
  'csrc/frames.c',
  'csrc/rigid_body.c',
  'csrc/model.c',
  'csrc/integrate.c',
  'csrc/envelope.c',
  'csrc/linalg.c',
  'csrc/airfoil.c',
  'csrc/naca0015_table.c',
  'csrc/flaplag_gen.c',
  'csrc/inflow.c',
  'csrc/main_rotor.c',
  'csrc/actuators.c',
  'csrc/powerplant.c',
  'csrc/tail_rotor.c',
  'csrc/fuselage.c',
  'csrc/fuselage_table.c',
  'csrc/empennage.c',
  'csrc/ground.c',
  'csrc/turbulence.c',
  'csrc/trim.c',
  'csrc/batch.c',
  'csrc/dense_solve.c',
  'csrc/lanes.c',
)

# The C core: strict warnings as errors (DESIGN.md Section 3).
# -fno-math-errno (sqrt without the errno fallback call) and -fno-trapping-math
# (selects between values computed unconditionally, without the branches that
# floating-point traps would need) let the lane loops of lanes.c
# vectorise.  Neither changes a value: the core never reads errno nor enables
# floating-point traps.  -ffp-contract=off: no fused multiply-adds the source
# does not write, so that every instruction set's kernel gives the same bits
# (GCC's ISO C mode implies it; clang contracts by default: with it, every
# bit-for-bit check of tests/c/test_lanes.c failed).  tests/cbuild.py builds
# the C tests with the same three.
core_lib = static_library('helisim_core', core_sources,
  include_directories: inc,
  c_args: lapacke_args + ['-fno-math-errno', '-fno-trapping-math', '-ffp-contract=off'],
  dependencies: [lapacke_dep, m_dep, threads_dep],
  override_options: ['werror=true'],
  pic: true,
  install: false)

numpy_inc = run_command(py, '-c', 'import numpy; print(numpy.get_include())',
  check: true).stdout().strip()

py.extension_module('_core', 'csrc/python/coremodule.c',
  include_directories: inc,
  c_args: ['-isystem', numpy_inc],
  override_options: ['werror=true'],
  link_with: core_lib,
  dependencies: [lapacke_dep, m_dep, threads_dep],
  install_rpath: rpath,
  subdir: 'helisim',
  install: true)

install_subdir('helisim',
  install_dir: py.get_install_dir(),
  exclude_directories: ['__pycache__'])
