# expect: fails=lesson_schedule mistake=unsmoothed
# Switches on the raw measure m_i (signal_smoothing forgotten).
def lesson_schedule(measures, thresholds, min_lesson_length):
    lesson, episodes, lessons = 0, 0, []
    for m in measures:
        episodes += 1
        if lesson < len(thresholds) and episodes >= min_lesson_length and m > thresholds[lesson]:
            lesson, episodes = lesson + 1, 0
        lessons.append(lesson)
    return np.array(lessons)
