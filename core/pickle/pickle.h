#pragma once
// Everything of core/pickle in one include: values, arrays, dicts, views, reader, writer.

#include "core/pickle/array.h"
#include "core/pickle/dict.h"
#include "core/pickle/dtype.h"
#include "core/pickle/pickle_reader.h"
#include "core/pickle/pickle_writer.h"
#include "core/pickle/value.h"
#include "core/pickle/view.h"
