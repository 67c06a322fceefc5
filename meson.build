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
  ob_inc = run_command(py, '-c',
    'import scipy_openblas32 as s; print(s.get_include_dir())', check: true).stdout().strip()
  ob_lib = run_command(py, '-c',
    'import scipy_openblas32 as s; print(s.get_lib_dir())', check: true).stdout().strip()
  ob_name = run_command(py, '-c',
    'import scipy_openblas32 as s; print(s.get_library())', check: true).stdout().strip()
  lapacke_dep = declare_dependency(
    compile_args: ['-I' + ob_inc],
    dependencies: cc.find_library(ob_name, dirs: [ob_lib]))
  lapacke_args = ['-DHS_SCIPY_OPENBLAS=1']
  # helisim/_core.so -> site-packages/scipy_openblas32/lib; helisim/__init__.py
  # also preloads the library, so other layouts work too.
  rpath = '$ORIGIN/../scipy_openblas32/lib'
endif

inc = include_directories('csrc/include', 'csrc')

core_sources = files(
  'csrc/status.c',
  'csrc/params.c',
  'csrc/frames.c',
  'csrc/rigid_body.c',
  'csrc/model.c',
  'csrc/integrate.c',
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
)

# The C core: strict warnings as errors (DESIGN.md Section 3).
core_lib = static_library('helisim_core', core_sources,
  include_directories: inc,
  c_args: lapacke_args,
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
