// Everything an application needs from dtrrt::transport.
#pragma once

#include "dtrrt/expected.hpp"
#include "dtrrt/transport/events.hpp"
#include "dtrrt/transport/message_fields.hpp"
#include "dtrrt/transport/messages.hpp"
#include "dtrrt/transport/options.hpp"
#include "dtrrt/transport/participant.hpp"
#include "dtrrt/transport/qos.hpp"
