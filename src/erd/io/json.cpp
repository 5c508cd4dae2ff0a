#include "erd/io/json.h"
