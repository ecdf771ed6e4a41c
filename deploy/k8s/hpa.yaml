# More replicas when the pods' CPU (2 cores requested each) runs above 70 %. New pods get calls as clients'
# connections age out (--max-connection-age) and they re-resolve the headless Service.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: quadify
  labels:
    app.kubernetes.io/name: quadify
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: quadify
  minReplicas: 3
  maxReplicas: 12
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
