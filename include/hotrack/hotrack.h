// hotrack/hotrack.h — the whole public API in one include.
#pragma once

#include "hotrack/camera.h"
#include "hotrack/eval.h"
#include "hotrack/export.h"
#include "hotrack/frame.h"
#include "hotrack/frame_source.h"
#include "hotrack/groundtruth.h"
#include "hotrack/hand_model.h"
#include "hotrack/opencv.h"
#include "hotrack/pose.h"
#include "hotrack/scene.h"
#include "hotrack/sequence.h"
#include "hotrack/status.h"
#include "hotrack/version.h"
