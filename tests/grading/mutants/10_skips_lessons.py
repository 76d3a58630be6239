# expect: fails=lesson_schedule mistake=skips_lessons
# Moves on to the highest lesson whose threshold the measure passes (several at once).
def lesson_schedule(measures, thresholds, min_lesson_length):
    lesson, smoothed, episodes, lessons = 0, 0.0, 0, []
    for m in measures:
        smoothed = 0.25 * smoothed + 0.75 * m
        episodes += 1
        if episodes >= min_lesson_length:
            new = max(lesson, int(np.sum(smoothed > np.asarray(thresholds))))
            if new != lesson:
                lesson, episodes = new, 0
        lessons.append(lesson)
    return np.array(lessons)
