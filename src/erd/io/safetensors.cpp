#include "erd/io/safetensors.h"
