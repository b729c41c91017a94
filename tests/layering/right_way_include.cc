// certify links path: its public headers are visible.
#include "vsplan/core/path/camera_path.h"
