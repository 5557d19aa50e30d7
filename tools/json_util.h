// certigeo CLI — JSON helpers: non-finite doubles become null (JSON has no inf/nan).
#pragma once

#include "api/json_number.h"

namespace certigeo::cli {

using api::Number;

}  // namespace certigeo::cli
