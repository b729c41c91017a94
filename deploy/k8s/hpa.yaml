# More planner replicas when the planning workers are busy: a plan is 10-100
# ms of one core, and each replica plans on as many workers as it has cores.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: vsplan
  labels: {app.kubernetes.io/name: vsplan}
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: vsplan}
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
